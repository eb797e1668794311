#include "dodge/plan/yaw_reference.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"

namespace dodge::plan {

double yaw_reference(const MpcParams& params, const StateVector& x, const Goal& goal,
                     const YawReferenceHistory& history) {
  const double vx = x[kVx], vy = x[kVy];
  const Vec3 to_goal = goal.p_w - x.segment<3>(kPx);
  const double d_goal = std::hypot(to_goal.x(), to_goal.y());
  const double held = goal.has_yaw ? goal.yaw
                                   : (history.valid ? history.previous : history.current_yaw);
  double ref;
  if (d_goal < params.yaw_reference_hold_goal_distance_m) {
    ref = held;
  } else if (std::hypot(vx, vy) > params.yaw_reference_min_speed_mps) {
    ref = std::atan2(vy, vx);
  } else if (d_goal > params.yaw_reference_min_goal_distance_m) {
    ref = std::atan2(to_goal.y(), to_goal.x());
  } else {
    ref = held;
  }
  return wrap_to_pi(ref);
}

}  // namespace dodge::plan
