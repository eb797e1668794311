#pragma once
// The MPC's QP solver: QpSolver at the condensed QP's capacities (mpc_params.hpp).
//
// Why a header of its own: QpSolver is the largest template in the project (~18 s of -O3 code
// generation per instance). It is instantiated once, in mpc_qp_solver.cpp; the extern template
// declaration below stops every other file that uses this size (the MPC, its tests, the QP
// benchmarks) from compiling it again.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/qp/qp_solver.hpp"

namespace dodge::qp {
extern template class QpSolver<plan::kMaxQpVars, plan::kMaxQpRows>;
}  // namespace dodge::qp

namespace dodge::plan {
using MpcQpSolver = qp::QpSolver<kMaxQpVars, kMaxQpRows>;  // Data: MpcQpData (condensing.hpp)
}  // namespace dodge::plan
