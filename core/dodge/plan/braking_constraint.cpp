#include "dodge/plan/braking_constraint.hpp"

#include <cmath>

namespace dodge::plan {

double braking_deceleration(const MpcParams& params) {
  return params.braking.deceleration_fraction * params.model.gravity *
         std::tan(params.limits.max_tilt_rad);
}

BrakingConstraintValue evaluate_braking_constraint(const Vec3& p, const Vec3& v, const Vec3& p_o,
                                                   const Vec3& v_o, const Mat3& sqrt_shape,
                                                   const BrakingParams& braking,
                                                   double deceleration_mps2) {
  BrakingConstraintValue out;
  const Vec3 q = sqrt_shape * (p - p_o);
  const double q_norm = q.norm();
  const Vec3 n = q_norm < 1e-9 ? Vec3::UnitX() : Vec3(q / q_norm);
  const Vec3 g_w = sqrt_shape * n;  // d|q|/dp; Omega^{1/2} is symmetric
  const double g_norm = g_w.norm();
  const Vec3 e = g_w / g_norm;
  out.distance_m = (q_norm - 1.0) / g_norm;
  const Vec3 w = v - v_o;
  out.closing_mps = -e.dot(w);
  // Miss distance of the straight relative line, in q units: q(t) = q + t w_q.
  const Vec3 w_q = sqrt_shape * w;
  const double w_q2 = w_q.squaredNorm();
  const double approach = -q.dot(w_q);  // > 0 while closing (the same sign as c)
  double gate = 0.0;
  if (approach > 0.0 && w_q2 > 1e-12) {
    const double miss_q = (q + (approach / w_q2) * w_q).norm();
    const double width = braking.gate_miss_q - 1.0;
    gate = width > 0.0 ? std::fmin(1.0, std::fmax(0.0, (braking.gate_miss_q - miss_q) / width))
                       : (miss_q < 1.0 ? 1.0 : 0.0);
  }
  out.gate = gate;
  const double c = out.closing_mps;
  const double c_pos = std::fmax(c, 0.0);
  const double stop_m = braking.reaction_time_s * c + c_pos * c_pos / (2.0 * deceleration_mps2);
  out.h = out.distance_m - braking.margin_m - gate * stop_m;
  out.gradient_p = e;
  out.gradient_v = (gate * (braking.reaction_time_s + c_pos / deceleration_mps2)) * e;
  return out;
}

}  // namespace dodge::plan
