#pragma once
// Validation of what the MPC is handed each step besides the state and the goal
// (dodge/validate.hpp): the predicted obstacles and the static boxes. prepare() rejects a step
// whose inputs fail with Status::InvalidInput.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/prediction.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/status.hpp"

namespace dodge::plan {

// Finite values, num_stages >= N and dt equal to the MPC's, positive semi-axes, SPD covariances.
Status validate_obstacles(const PredictedObstacleList& obstacles, const MpcParams& params);
// Finite corners with min_w <= max_w in every axis.
Status validate_static_boxes(const StaticBoxList& boxes);

}  // namespace dodge::plan
