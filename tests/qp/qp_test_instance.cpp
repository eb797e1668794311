// The one explicit instantiation of the QP tests' solver size (see qp_test_instance.hpp).
#include "qp_test_instance.hpp"

namespace dodge::qp {
template class QpSolver<test::kTestQpVars, test::kTestQpRows>;
}  // namespace dodge::qp
