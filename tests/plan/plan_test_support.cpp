#include "plan_test_support.hpp"

#include <algorithm>

namespace dodge::test {

InputVector next_linearization_u0(const plan::CcMpc& mpc) {
  if (!mpc.has_plan()) return InputVector::Zero();
  const int age = mpc.info().plan_age + 1;  // prepare() ages the plan by one step
  if (age >= mpc.params().num_stages) return InputVector::Zero();  // run out: prepare() drops it
  return mpc.plan().u[age];
}

double unclamped_input_excess(const plan::CcMpc& mpc, const InputVector& lin_u0) {
  if (mpc.info().fallback || mpc.params().max_sqp_iterations != 1) return -INFINITY;
  // u0 = lin.u0 + dU0 before clamp_command (cc_mpc.cpp, solve_iteration).
  const InputVector u = lin_u0 + mpc.qp_solver().solution().x.head<kInputDim>();
  const BebopLimits& l = mpc.params().limits;
  const double bound[kInputDim] = {l.max_tilt_rad, l.max_tilt_rad, l.max_vz_cmd_mps,
                                   l.max_yaw_rate_rad_s};
  double excess = -INFINITY;
  for (int i = 0; i < kInputDim; ++i) excess = std::fmax(excess, std::fabs(u[i]) - bound[i]);
  return excess;
}

double distance_to_ellipsoid_surface(const Vec3& p, const Vec3& centre, const Vec3& semi_axes,
                                     double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Vec3 d = p - centre;
  // Into the ellipsoid's frame, folded into the positive octant (symmetry).
  Vec3 y(std::fabs(c * d.x() + s * d.y()), std::fabs(-s * d.x() + c * d.y()), std::fabs(d.z()));
  const Vec3& a = semi_axes;
  const double inside = (y.array() / a.array()).square().sum();
  if (inside <= 1.0) {
    // Inside: the smallest distance to the surface is at most min_i (a_i - y_i) scaled; report
    // the negative of a conservative (too small in magnitude is fine: any negative fails).
    return -std::max(1e-12, (1.0 - std::sqrt(inside)) * a.minCoeff());
  }
  // Outside: closest point x_i = a_i^2 y_i / (a_i^2 + t) with F(t) = sum (a_i y_i/(a_i^2+t))^2 = 1,
  // F decreasing on t >= 0; bisection to machine precision.
  auto f = [&](double t) {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double r = a[i] * y[i] / (a[i] * a[i] + t);
      sum += r * r;
    }
    return sum - 1.0;
  };
  double lo = 0.0, hi = y.norm() * a.maxCoeff() + 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (f(mid) > 0.0) lo = mid; else hi = mid;
  }
  const double t = 0.5 * (lo + hi);
  Vec3 x;
  for (int i = 0; i < 3; ++i) x[i] = a[i] * a[i] * y[i] / (a[i] * a[i] + t);
  return (y - x).norm();
}

AvoidanceScenario random_avoidance_scenario(std::mt19937_64& rng, const plan::MpcParams& params) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  AvoidanceScenario s;
  s.state = hover_state(Vec3(0.0, 0.0, 1.5), 0.3 * (u(rng) - 0.5));
  s.state.x[kVx] = 0.3 + 1.2 * u(rng);
  s.state.x[kVy] = 0.6 * (u(rng) - 0.5);
  s.state.x[kTheta] = 0.1 * u(rng);
  s.goal.p_w = Vec3(5.0 + 3.0 * u(rng), 3.0 * (u(rng) - 0.5), 1.2 + 0.6 * u(rng));
  const int k = 1 + static_cast<int>(2.0 * u(rng));
  for (int o = 0; o < k; ++o) {
    const Vec3 p(2.0 + 2.5 * u(rng), 1.6 * (u(rng) - 0.5), o == 0 ? 0.85 : 1.5);
    const Vec3 v(1.0 * (u(rng) - 0.5), 1.6 * (u(rng) - 0.5), 0.0);
    const Vec3 axes(0.2 + 0.3 * u(rng), 0.2 + 0.3 * u(rng), o == 0 ? 1.47 : 0.4);
    s.obstacles.push_back(constant_velocity_obstacle(o, p, v, axes, 3.0 * u(rng),
                                                     params.num_stages, params.dt_s,
                                                     0.05 + 0.1 * u(rng), 0.004));
  }
  return s;
}

}  // namespace dodge::test
