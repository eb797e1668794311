#pragma once
// The QP tests' own solver size (random QPs up to n = 120, m = 400), compiled once in
// qp_test_instance.cpp together with the test helpers (random QPs, the KKT check) at this size
// and at the MPC's: the extern declarations keep each test file from compiling them again
// (see dodge/plan/mpc_qp_solver.hpp, which does the same for the MPC's solver).
#include "dodge/plan/mpc_qp_solver.hpp"
#include "dodge/qp/qp_solver.hpp"
#include "qp_test_support.hpp"

namespace dodge::qp::test {
inline constexpr int kTestQpVars = 120;
inline constexpr int kTestQpRows = 400;
}  // namespace dodge::qp::test

namespace dodge::qp {
extern template class QpSolver<test::kTestQpVars, test::kTestQpRows>;
}  // namespace dodge::qp

namespace dodge::qp::test {
#define DODGE_QP_TEST_HELPERS(N, M)                                                        \
  extern template void make_random_qp<N, M>(QpData<N, M>&, const RandomQpShape&, unsigned); \
  extern template KktReport check_kkt<N, M>(const QpData<N, M>&, const QpSolution<N, M>&);
DODGE_QP_TEST_HELPERS(kTestQpVars, kTestQpRows)
DODGE_QP_TEST_HELPERS(plan::kMaxQpVars, plan::kMaxQpRows)
#undef DODGE_QP_TEST_HELPERS
}  // namespace dodge::qp::test
