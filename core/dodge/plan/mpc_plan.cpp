#include "dodge/plan/mpc_plan.hpp"

#include "dodge/plan/linearization.hpp"

namespace dodge::plan {

void fly_plan(const MpcParams& params, int num_stages, double t0_s, const StateVector& x0,
              MpcPlan* plan) {
  plan->num_stages = num_stages;
  plan->dt_s = params.dt_s;
  plan->t0_s = t0_s;
  plan->x[0] = x0;
  roll_out(params, num_stages, plan->u, plan->x);
}

}  // namespace dodge::plan
