#include "dodge/plan/chance_constraint.hpp"

#include <cmath>

namespace dodge::plan {

Mat3 ellipsoid_sqrt_shape(const Vec3& semi_axes, double yaw_w, double mav_radius) {
  const double c = std::cos(yaw_w), s = std::sin(yaw_w);
  Mat3 r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  const Vec3 inv(1.0 / (semi_axes.x() + mav_radius), 1.0 / (semi_axes.y() + mav_radius),
                 1.0 / (semi_axes.z() + mav_radius));
  return r * inv.asDiagonal() * r.transpose();
}

ChanceConstraintValue evaluate_chance_constraint(const Vec3& p, const Vec3& p_obstacle,
                                                 const Mat3& sqrt_shape, const Mat3& sigma_sum,
                                                 double c) {
  ChanceConstraintValue out;
  const Vec3 q = sqrt_shape * (p - p_obstacle);
  const double q_norm = q.norm();
  out.q_norm = q_norm;
  const bool degenerate = q_norm < 1e-9;
  const Vec3 n = degenerate ? Vec3::UnitX() : Vec3(q / q_norm);
  const Mat3 sigma_q = sqrt_shape * sigma_sum * sqrt_shape;  // Omega^{1/2} symmetric
  const Vec3 sigma_n = sigma_q * n;
  const double spread = std::sqrt(2.0 * n.dot(sigma_n));
  out.g = q_norm - 1.0 - c * spread;
  // d|q|/dp = Omega^{1/2} n; d spread/dp = Omega^{1/2} (I - n n^T) 2 Sigma_q n / (spread |q|).
  Vec3 grad = sqrt_shape * n;
  if (!degenerate && spread > 0.0) {
    const Vec3 tangential = sigma_n - n * n.dot(sigma_n);
    grad -= (c * 2.0 / (spread * q_norm)) * (sqrt_shape * tangential);
  }
  out.gradient = grad;
  return out;
}

}  // namespace dodge::plan
