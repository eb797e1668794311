// The one explicit instantiation of the QP tests' solver size and of the test helpers at the
// two sizes the tests use (see qp_test_instance.hpp).
#include "qp_test_instance.hpp"

namespace dodge::qp {
template class QpSolver<test::kTestQpVars, test::kTestQpRows>;
}  // namespace dodge::qp

namespace dodge::qp::test {
#define DODGE_QP_TEST_HELPERS(N, M)                                                 \
  template void make_random_qp<N, M>(QpData<N, M>&, const RandomQpShape&, unsigned); \
  template KktReport check_kkt<N, M>(const QpData<N, M>&, const QpSolution<N, M>&);
DODGE_QP_TEST_HELPERS(kTestQpVars, kTestQpRows)
DODGE_QP_TEST_HELPERS(plan::kMaxQpVars, plan::kMaxQpRows)
#undef DODGE_QP_TEST_HELPERS
}  // namespace dodge::qp::test
