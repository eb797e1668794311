#include "dodge/math/rotation.hpp"

#include <cmath>

namespace dodge {

Eigen::Quaterniond quaternion_from_euler(const EulerZyx& e) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(e.yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(e.pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(e.roll, Eigen::Vector3d::UnitX());
  return q.normalized();
}

Eigen::Matrix3d rotation_from_euler(const EulerZyx& e) {
  const double cr = std::cos(e.roll), sr = std::sin(e.roll);
  const double cp = std::cos(e.pitch), sp = std::sin(e.pitch);
  const double cy = std::cos(e.yaw), sy = std::sin(e.yaw);
  Eigen::Matrix3d r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
       sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
       -sp, cp * sr, cp * cr;
  return r;
}

EulerZyx euler_from_rotation(const Eigen::Matrix3d& r) {
  EulerZyx e;
  const double s = -r(2, 0);
  if (std::fabs(s) >= 1.0 - 1e-12) {
    // Gimbal lock: roll and yaw turn about the same axis; put it all in yaw.
    e.pitch = std::copysign(0.5 * 3.14159265358979323846, s);
    e.roll = 0.0;
    e.yaw = std::atan2(-r(0, 1), r(1, 1));
  } else {
    e.pitch = std::asin(s);
    e.roll = std::atan2(r(2, 1), r(2, 2));
    e.yaw = std::atan2(r(1, 0), r(0, 0));
  }
  return e;
}

EulerZyx euler_from_quaternion(const Eigen::Quaterniond& q) {
  return euler_from_rotation(q.normalized().toRotationMatrix());
}

bool is_unit_quaternion(const Eigen::Quaterniond& q, double tol) {
  const auto& c = q.coeffs();
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(c[i])) return false;
  return std::fabs(c.norm() - 1.0) <= tol;
}

}  // namespace dodge
