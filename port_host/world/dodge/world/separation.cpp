#include "dodge/world/separation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dodge::world {
namespace {

// The point into the frame of a z-rotated shape centred at `center`.
Vec3 to_local(const Vec3& p_w, const Vec3& center, double yaw_rad) {
  const Vec3 d = p_w - center;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return Vec3(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
}

// Distance from y (all components >= 0) to the ellipsoid with semi-axes e (e0 >= e1 >= e2 > 0),
// after Eberly, "Distance from a Point to an Ellipse, an Ellipsoid, or a Hyperellipsoid": the
// closest point is x_i = e_i^2 y_i / (t + e_i^2) with t the unique root of
// F(t) = sum (e_i y_i / (t + e_i^2))^2 - 1 on t > -e2^2, found by bisection to machine
// precision. Components with y_i = 0 drop out (the lower-dimensional case), handled by
// recursion on the remaining axes and the disc test below.
double distance_sorted(const std::array<double, 3>& e, const std::array<double, 3>& y) {
  // Axes where the point is off the principal plane take part in the root; the rest may not.
  std::array<double, 3> ea{}, ya{};
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    if (y[i] > 0.0) {
      ea[n] = e[i];
      ya[n] = y[i];
      ++n;
    }
  }
  if (n == 0) return e[2];  // the centre: the nearest surface point is the end of the short axis
  const double e_min_active = ea[n - 1];
  // If the smallest semi-axis is inactive (y = 0 there), the closest point may lie off the
  // plane: this happens when the point is inside the "focal disc" of the active axes.
  if (y[2] == 0.0 && n < 3) {
    // Candidate with x_2 != 0: x_i = e_i^2 y_i / (e_i^2 - e2^2) for active i, needs sum <= 1.
    double sum = 0.0;
    bool valid = true;
    std::array<double, 3> x{};
    for (int i = 0; i < 2; ++i) {
      if (y[i] > 0.0) {
        const double denom = e[i] * e[i] - e[2] * e[2];
        if (denom <= 0.0) {
          valid = false;
          break;
        }
        x[i] = e[i] * e[i] * y[i] / denom;
        sum += (x[i] / e[i]) * (x[i] / e[i]);
      }
    }
    if (valid && sum < 1.0) {
      x[2] = e[2] * std::sqrt(1.0 - sum);
      double d2 = x[2] * x[2];
      for (int i = 0; i < 2; ++i) d2 += (x[i] - y[i]) * (x[i] - y[i]);
      return std::sqrt(d2);
    }
  }
  // F is strictly decreasing on (-e_min^2, inf); bracket its root.
  const auto f = [&](double t) {
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = ea[i] * ya[i] / (t + ea[i] * ea[i]);
      s += r * r;
    }
    return s - 1.0;
  };
  double lo = -e_min_active * e_min_active + e_min_active * ya[n - 1];
  double hi = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = ea[i] * ya[i];
    hi += v * v;
  }
  hi = std::sqrt(hi);  // F(hi) <= 0
  // lo: F(lo) >= 0 since the last term alone is >= 1 there.
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (f(mid) > 0.0)
      lo = mid;
    else
      hi = mid;
  }
  const double t = 0.5 * (lo + hi);
  double d2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = ea[i] * ea[i] * ya[i] / (t + ea[i] * ea[i]);
    d2 += (x - ya[i]) * (x - ya[i]);
  }
  return std::sqrt(d2);
}

}  // namespace

double distance_to_ellipsoid(const Vec3& p_w, const Vec3& center, const Vec3& semi_axes,
                             double yaw_rad) {
  const Vec3 local = to_local(p_w, center, yaw_rad);
  // Sort the axes by decreasing semi-axis length, reflect into the first octant.
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return semi_axes[a] > semi_axes[b]; });
  std::array<double, 3> e{}, y{};
  double inside = 0.0;
  for (int i = 0; i < 3; ++i) {
    e[i] = semi_axes[order[i]];
    y[i] = std::abs(local[order[i]]);
    inside += (y[i] / e[i]) * (y[i] / e[i]);
  }
  const double d = distance_sorted(e, y);
  return inside < 1.0 ? -d : d;
}

double distance_to_box(const Vec3& p_w, const Vec3& center, const Vec3& size, double yaw_rad) {
  const Vec3 q = to_local(p_w, center, yaw_rad).cwiseAbs() - 0.5 * size;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

double distance_to_cylinder(const Vec3& p_w, const Vec3& center, double radius, double height) {
  const Vec3 d = p_w - center;
  const double radial = std::hypot(d.x(), d.y()) - radius;
  const double axial = std::abs(d.z()) - 0.5 * height;
  const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  const double inside = std::min(std::max(radial, axial), 0.0);
  return outside + inside;
}

}  // namespace dodge::world
