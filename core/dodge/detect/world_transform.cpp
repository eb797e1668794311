#include "dodge/detect/world_transform.hpp"

#include <cmath>

#include "dodge/math/rotation.hpp"

namespace dodge {

void to_world(const Mat3& sigma_p_b, const Mat3& sigma_s_b, const PoseEstimate& pose,
              Detection& d) {
  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  d.p_w = r_wb * d.p_b + pose.p_w;                                    // eq. 4
  d.sigma_p_w = r_wb * sigma_p_b * r_wb.transpose() + pose.sigma_p_w;  // eq. 4, erratum 1
  const EulerZyx e = euler_from_rotation(r_wb);
  const double c_theta = std::cos(e.pitch), c_phi = std::cos(e.roll);
  const Vec3 r_s(c_theta, c_phi, 1.0 / (c_theta * c_phi));  // eq. 4's R_B,s (diagonal)
  d.size_w = r_s.cwiseProduct(d.size_b);
  d.sigma_s = r_s.asDiagonal() * sigma_s_b * r_s.asDiagonal();
  // "Facing the camera": the box's l axis along the horizontal line of sight.
  const Vec3 sight = d.p_w - pose.p_w;
  d.yaw_w = std::atan2(sight.y(), sight.x());
}

}  // namespace dodge
