#pragma once
// Angle helpers. Angles compare only after wrapping (erratum 4, docs/design.md).
#include <cmath>

namespace dodge {

inline constexpr double kPi = 3.14159265358979323846;

inline constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
inline constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi]. Non-finite input comes back unchanged (NaN stays NaN) so that
// validation upstream, not this helper, decides what to do with it.
inline double wrap_to_pi(double a) {
  if (!std::isfinite(a)) return a;
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

// The signed smallest rotation from b to a, in (-pi, pi].
inline double angle_difference(double a, double b) { return wrap_to_pi(a - b); }

}  // namespace dodge
