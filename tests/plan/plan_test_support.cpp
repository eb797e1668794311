#include "plan_test_support.hpp"

#include <algorithm>

namespace dodge::test {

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

}  // namespace dodge::test
