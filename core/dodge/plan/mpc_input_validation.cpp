#include "dodge/plan/mpc_input_validation.hpp"

#include <cmath>

#include "dodge/math/symmetric.hpp"
#include "dodge/validate.hpp"

namespace dodge::plan {

Status validate_dims(const MpcParams& params) {
  if (params.braking.enabled && !kMpcDims.braking_rows) return Status::InvalidInput;
  if (params.fov.enabled && kMpcDims.fov_planes_per_stage == 0) return Status::InvalidInput;
  if (params.static_obstacles.enabled && kMpcDims.static_faces_per_stage == 0)
    return Status::InvalidInput;
  if (params.num_stages > kMpcDims.horizon) return Status::InvalidInput;
  return Status::Ok;
}

Status validate_obstacles(const PredictedObstacleList& obstacles, const MpcParams& params) {
  const int n = params.num_stages;
  for (const PredictedObstacle& o : obstacles) {
    if (o.num_stages < n || o.num_stages > kMaxHorizon) return Status::InvalidInput;
    if (!(std::fabs(o.dt_s - params.dt_s) <= 1e-9 * (1.0 + params.dt_s)))
      return Status::InvalidInput;
    if (!all_finite(o.semi_axes) || !(o.semi_axes.minCoeff() > 0.0) ||
        !(o.semi_axes.maxCoeff() < 1e3) || !std::isfinite(o.yaw_w) || !all_finite(o.v_w))
      return Status::InvalidInput;
    for (int k = 0; k <= n; ++k)
      if (!all_finite(o.p_w[k]) || !is_covariance(o.sigma_p_w[k])) return Status::InvalidInput;
  }
  return Status::Ok;
}

Status validate_static_boxes(const StaticBoxList& boxes) {
  for (const StaticBox& b : boxes)
    if (!all_finite(b.min_w) || !all_finite(b.max_w) ||
        !(b.min_w.array() <= b.max_w.array()).all() || !(b.sigma_m >= 0.0) ||
        !std::isfinite(b.sigma_m))
      return Status::InvalidInput;
  return Status::Ok;
}

}  // namespace dodge::plan
