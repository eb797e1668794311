#pragma once
// Validation of what the MPC is handed besides its parameters' values: whether the build's
// dimensions hold the constraint families the parameters enable (the constructor), and each
// step's predicted obstacles and static boxes (prepare(), besides the state and the goal of
// dodge/validate.hpp). What fails is Status::InvalidInput.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/prediction.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/status.hpp"

namespace dodge::plan {

// Whether the build has the rows params enable (mpc_dims.hpp): the braking rows.
Status validate_dims(const MpcParams& params);
// Finite values, num_stages >= N and dt equal to the MPC's, positive semi-axes, SPD covariances.
Status validate_obstacles(const PredictedObstacleList& obstacles, const MpcParams& params);
// Finite corners with min_w <= max_w in every axis.
Status validate_static_boxes(const StaticBoxList& boxes);

}  // namespace dodge::plan
