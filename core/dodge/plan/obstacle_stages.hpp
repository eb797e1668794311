#pragma once
// A predicted obstacle as the MPC's problem holds it (MpcObstacleStages of mpc_problem.hpp): its
// inflated ellipsoid (erratum 3), centre and covariance per stage, the radius and vertical scale
// of its collision potential (eq. 15) and whether the braking rows apply to it.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/prediction.hpp"

namespace dodge::plan {

// Writes stages 0..params.num_stages of dst from src (validated: validate_obstacles).
void set_obstacle_stages(const PredictedObstacle& src, const MpcParams& params,
                         MpcObstacleStages* dst);

}  // namespace dodge::plan
