#include "dodge/math/erfinv.hpp"

#include <cmath>
#include <limits>

namespace dodge {
namespace {

// Starting guess for 0 < y < 1. Giles (2010), "Approximating the erfinv function", is accurate to
// ~1e-7 where single precision can represent y (1 - y >= 6e-8) and degrades beyond (1e-1
// relative at 1 - y = 1e-16), so the far tail starts from the asymptotic
// erfc(x) ~ exp(-x^2) / (x sqrt(pi)) solved by fixed-point iteration.
double erfinv_initial_guess(double y) {
  const double q = 1.0 - y;
  if (q < 1e-7) {
    const double sqrt_pi = 1.7724538509055160;
    double x = std::sqrt(-std::log(q));
    for (int i = 0; i < 4; ++i) x = std::sqrt(-std::log(sqrt_pi * x * q));
    return x;
  }
  double w = -std::log((1.0 - y) * (1.0 + y));
  double p;
  if (w < 5.0) {
    w -= 2.5;
    p = 2.81022636e-08;
    p = 3.43273939e-07 + p * w;
    p = -3.5233877e-06 + p * w;
    p = -4.39150654e-06 + p * w;
    p = 0.00021858087 + p * w;
    p = -0.00125372503 + p * w;
    p = -0.00417768164 + p * w;
    p = 0.246640727 + p * w;
    p = 1.50140941 + p * w;
  } else {
    w = std::sqrt(w) - 3.0;
    p = -0.000200214257;
    p = 0.000100950558 + p * w;
    p = 0.00134934322 + p * w;
    p = -0.00367342844 + p * w;
    p = 0.00573950773 + p * w;
    p = -0.0076224613 + p * w;
    p = 0.00943887047 + p * w;
    p = 1.00167406 + p * w;
    p = 2.83297682 + p * w;
  }
  return p * y;
}

}  // namespace

double erfinv(double y) {
  if (std::isnan(y) || y < -1.0 || y > 1.0) return std::numeric_limits<double>::quiet_NaN();
  if (y == 1.0) return std::numeric_limits<double>::infinity();
  if (y == -1.0) return -std::numeric_limits<double>::infinity();
  if (y < 0.0) return -erfinv(-y);  // odd function; keeps the tail arithmetic on one side
  if (y == 0.0) return 0.0;

  // Refine with Halley steps on f(x) = erf(x) - y. In the tail the residual is formed as
  // (1 - y) - erfc(x): 1 - y is exact for y >= 0.5 (Sterbenz) and erfc keeps its relative
  // accuracy, so the answer stays accurate where erf(x) - y would cancel.
  const double two_over_sqrt_pi = 1.1283791670955126;
  const bool tail = y >= 0.5;
  const double one_minus_y = 1.0 - y;
  double x = erfinv_initial_guess(y);
  for (int iteration = 0; iteration < 8; ++iteration) {
    const double f = tail ? one_minus_y - std::erfc(x) : std::erf(x) - y;
    const double df = two_over_sqrt_pi * std::exp(-x * x);
    if (f == 0.0 || df == 0.0) break;
    const double newton = f / df;
    const double step = newton / (1.0 + x * newton);  // Halley: f'' = -2 x f'
    x -= step;
    if (std::fabs(step) <= 1e-17 * std::fabs(x)) break;
  }
  return x;
}

}  // namespace dodge
