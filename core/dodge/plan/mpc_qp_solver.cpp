// The one explicit instantiation of the MPC's QP solver (see mpc_qp_solver.hpp).
#include "dodge/plan/mpc_qp_solver.hpp"

namespace dodge::qp {
template class QpSolver<plan::kMaxQpVars, plan::kMaxQpRows>;
}  // namespace dodge::qp
