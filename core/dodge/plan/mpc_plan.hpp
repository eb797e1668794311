#pragma once
// MpcPlan: a plan of the MPC, the inputs u_0..u_{N-1} and the states x_0..x_N they fly from
// x_0 on the nominal model (discretization.hpp). Also the SQP's iterate and the line search's
// trial point.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

struct MpcPlan {
  int num_stages = 0;
  double dt_s = 0.0;
  double t0_s = 0.0;                 // time of x[0]
  StateVector x[kMaxHorizon + 1];    // planned states, x[0] = the state estimate
  InputVector u[kMaxHorizon];        // planned inputs
};

// Sets the plan's stages, dt and t0 and flies its inputs u[0..num_stages) from x0 into x.
void fly_plan(const MpcParams& params, int num_stages, double t0_s, const StateVector& x0,
              MpcPlan* plan);

}  // namespace dodge::plan
