#include "dodge/port/state_from_poses.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"

namespace dodge::port {

MavState state_from_poses(const PoseTrack& poses, double t_s) {
  constexpr double kHalfSpanS = 0.05;
  const PoseEstimate now = poses.at(t_s);
  PoseEstimate before, after;
  const bool has_before = poses.lookup(t_s - kHalfSpanS, before);
  const bool has_after = poses.lookup(t_s + kHalfSpanS, after);
  MavState s;
  s.t_s = t_s;
  s.x.setZero();
  s.x.segment<3>(kPx) = now.p_w;
  if (has_before && has_after) s.x.segment<3>(kVx) = (after.p_w - before.p_w) / (2.0 * kHalfSpanS);
  const EulerZyx e = euler_from_quaternion(now.q_wb);
  s.x[kPhi] = e.roll;
  s.x[kTheta] = e.pitch;
  s.x[kPsi] = e.yaw;
  s.gamma.setZero();
  s.gamma.block<3, 3>(kPx, kPx) = now.sigma_p_w;
  s.gamma.block<3, 3>(kVx, kVx) = Mat3::Identity() * (0.05 * 0.05);
  const double sigma_angle = deg_to_rad(0.5);
  s.gamma.block<3, 3>(kPhi, kPhi) = Mat3::Identity() * (sigma_angle * sigma_angle);
  return s;
}

}  // namespace dodge::port
