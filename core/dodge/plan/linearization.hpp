#pragma once
// The nominal trajectory of an RTI/SQP iteration and its sensitivities: x_{k+1} = F(x_k, u_k)
// rolled out from x_0 with the RK4 map, A_k, B_k per stage, and the condensed sensitivities
// dx_k/dU (states eliminated: the QP's variables are the input corrections only) and dx_k/dx_0.
#include <Eigen/Core>

#include "dodge/plan/discretization.hpp"
#include "dodge/plan/mpc_params.hpp"

namespace dodge::plan {

// dx_k / dU for U = [u_0 .. u_{N-1}]: only the leading 4k columns are non-zero (causality).
using InputSensitivity = Eigen::Matrix<double, kStateDim, kMaxInputVars>;

struct Linearization {
  int num_stages = 0;
  StateVector x[kMaxHorizon + 1];      // x[0] is the linearisation point of the initial state
  InputVector u[kMaxHorizon];
  StateJacobian a[kMaxHorizon];        // A_k = dx_{k+1}/dx_k
  InputJacobian b[kMaxHorizon];        // B_k = dx_{k+1}/du_k
  InputSensitivity dx_du[kMaxHorizon + 1];
  StateJacobian dx_dx0[kMaxHorizon + 1];
};

// Rolls out lin->x[1..N] from lin->x[0] with lin->u and fills every sensitivity.
// dx_du[k+1] = A_k dx_du[k] + B_k in block column k; dx_dx0[k+1] = A_k dx_dx0[k].
void linearize(const MpcParams& params, Linearization* lin);

// The nonlinear roll-out alone: x[k+1] = F(x[k], u[k]) for k < num_stages.
void roll_out(const MpcParams& params, int num_stages, const InputVector* u, StateVector* x);

}  // namespace dodge::plan
