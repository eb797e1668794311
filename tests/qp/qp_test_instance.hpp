#pragma once
// The QP tests' own solver size (random QPs up to n = 120, m = 400), compiled once in
// qp_test_instance.cpp: the extern declaration keeps each test file from compiling the solver
// again (see dodge/plan/mpc_qp_solver.hpp, which does the same for the MPC's size).
#include "dodge/qp/qp_solver.hpp"

namespace dodge::qp::test {
inline constexpr int kTestQpVars = 120;
inline constexpr int kTestQpRows = 400;
}  // namespace dodge::qp::test

namespace dodge::qp {
extern template class QpSolver<test::kTestQpVars, test::kTestQpRows>;
}  // namespace dodge::qp
