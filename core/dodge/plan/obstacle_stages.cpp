#include "dodge/plan/obstacle_stages.hpp"

#include "dodge/plan/chance_constraint.hpp"

namespace dodge::plan {

void set_obstacle_stages(const PredictedObstacle& src, const MpcParams& params,
                         MpcObstacleStages* out) {
  MpcObstacleStages& dst = *out;
  const int n = params.num_stages;
  const Mat3 shape = ellipsoid_sqrt_shape(src.semi_axes, src.yaw_w, params.mav_radius_m);
  for (int k = 0; k <= n; ++k) {
    dst.sqrt_shape[k] = shape;
    dst.p_w[k] = src.p_w[k];
    dst.sigma_p_w[k] = src.sigma_p_w[k];
  }
  const double r = params.mav_radius_m, margin = params.weights.collision_margin_m;
  if (params.weights.collision_potential_ellipsoid) {
    // The potential's level set at r_o is the inflated ellipsoid grown by the margin, with
    // the horizontal semi-axis as the radius (collision_potential_ellipsoid in mpc_params).
    const double horizontal = src.semi_axes.head<2>().maxCoeff() + r;
    dst.logistic_radius_m = horizontal + margin;
    dst.logistic_vertical_scale = horizontal / (src.semi_axes.z() + r);
  } else {
    dst.logistic_radius_m = src.semi_axes.maxCoeff() + r + margin;
    dst.logistic_vertical_scale = 1.0;
  }
  dst.v_w = src.v_w;
  dst.braking = params.braking.enabled && (src.dynamic || !params.braking.dynamic_only) &&
                !(src.coasting && params.braking.skip_coasting);
}

}  // namespace dodge::plan
