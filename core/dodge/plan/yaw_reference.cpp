#include "dodge/plan/yaw_reference.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"

namespace dodge::plan {

double look_at_offset(const MpcParams& params, double psi, const Vec3& p_w,
                      const Vec3& look_at_w) {
  const double max_offset = params.yaw_look_at_max_offset_rad;
  const double dx = look_at_w.x() - p_w.x(), dy = look_at_w.y() - p_w.y();
  const double d = std::hypot(dx, dy);
  if (!(max_offset > 0.0) || !(d < params.yaw_look_at_far_m) || d < 1e-9) return 0.0;
  const double span = params.yaw_look_at_far_m - params.yaw_look_at_near_m;
  const double weight =
      d <= params.yaw_look_at_near_m || !(span > 0.0) ? 1.0
                                                      : (params.yaw_look_at_far_m - d) / span;
  const double off = angle_difference(std::atan2(dy, dx), psi);
  return weight * std::fmax(-max_offset, std::fmin(max_offset, off));
}

const Vec3* nearest_dynamic_obstacle(const MpcParams& params,
                                     const PredictedObstacleList& obstacles, int k,
                                     const Vec3& p_w) {
  if (!(params.yaw_look_at_max_offset_rad > 0.0)) return nullptr;
  const Vec3* best = nullptr;
  double best_d = INFINITY;
  for (const PredictedObstacle& o : obstacles) {
    if (!o.dynamic || k > o.num_stages) continue;
    const double d = std::hypot(o.p_w[k].x() - p_w.x(), o.p_w[k].y() - p_w.y());
    if (d < best_d) {  // ties: the first (the tracker's ranking)
      best_d = d;
      best = &o.p_w[k];
    }
  }
  return best;
}

double yaw_reference(const MpcParams& params, const StateVector& x, const Goal& goal,
                     const YawReferenceHistory& history, const Vec3* look_at) {
  const double vx = x[kVx], vy = x[kVy];
  const Vec3 to_goal = goal.p_w - x.segment<3>(kPx);
  const double d_goal = std::hypot(to_goal.x(), to_goal.y());
  const double held = goal.has_yaw ? goal.yaw
                                   : (history.valid ? history.previous : history.current_yaw);
  double ref;
  if (d_goal < params.yaw_reference_hold_goal_distance_m) {
    ref = held;
  } else if (goal.look_toward && d_goal > params.yaw_reference_min_goal_distance_m) {
    ref = std::atan2(to_goal.y(), to_goal.x());
  } else if (std::hypot(vx, vy) > params.yaw_reference_min_speed_mps) {
    ref = std::atan2(vy, vx);
  } else if (d_goal > params.yaw_reference_min_goal_distance_m) {
    ref = std::atan2(to_goal.y(), to_goal.x());
  } else {
    ref = held;
  }
  if (look_at && d_goal >= params.yaw_reference_hold_goal_distance_m)
    ref += look_at_offset(params, ref, x.segment<3>(kPx), *look_at);
  return wrap_to_pi(ref);
}

}  // namespace dodge::plan
