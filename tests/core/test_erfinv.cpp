#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "dodge/math/erfinv.hpp"

using dodge::erfinv;

TEST_CASE("erfinv matches high-precision references") {
  // Reference values from mpmath (50 digits) at the exact double y.
  struct Ref {
    double y, x;
  };
  const Ref refs[] = {
      {0.1, 0.088855990494257691974},     {0.5, 0.47693627620446987338},
      {0.94, 1.3299219143360635271},      {0.9, 1.1630871536766741628},
      {0.99, 1.8213863677184494559},      {0.999999, 3.4589107372754987775},
      {-0.3, -0.27246271472675434502},    {0.999999999999, 5.0420318985726961301},
      {1.0 - 0x1p-52, 5.8050186831934533002}, {1e-300, 8.8622692545275803586e-301},
      {1e-08, 8.8622692545275805539e-9},  {-0.9999, -2.7510639057120796917},
  };
  for (const Ref& r : refs) {
    INFO("y = " << r.y);
    REQUIRE(std::fabs(erfinv(r.y) - r.x) <= 1e-12 * std::fabs(r.x));
  }
}

TEST_CASE("erfinv inverts erf over (-1, 1)", "[property]") {
  // y = erf(x) on a dense grid; the residual erf(erfinv(y)) - y is at rounding level, and in
  // the tail erfc(erfinv(y)) matches 1 - y to 1e-12 relative.
  for (double x = -5.8; x <= 5.8; x += 0.0137) {
    const double y = std::erf(x);
    if (std::fabs(y) >= 1.0) continue;
    const double xi = erfinv(y);
    INFO("x = " << x << ", y = " << y);
    REQUIRE(std::isfinite(xi));
    REQUIRE(std::fabs(std::erf(xi) - y) <= 4e-16);
    if (y > 0.5) {
      REQUIRE(std::fabs(std::erfc(xi) - (1.0 - y)) <= 1e-12 * (1.0 - y));
    }
    if (std::fabs(x) < 2.0) REQUIRE(std::fabs(xi - x) <= 1e-12 * std::fmax(1.0, std::fabs(x)));
  }
}

TEST_CASE("erfinv is odd and handles the end points and bad input") {
  REQUIRE(erfinv(0.0) == 0.0);
  REQUIRE(erfinv(-0.7) == -erfinv(0.7));
  REQUIRE(erfinv(1.0) == std::numeric_limits<double>::infinity());
  REQUIRE(erfinv(-1.0) == -std::numeric_limits<double>::infinity());
  REQUIRE(std::isnan(erfinv(1.0000001)));
  REQUIRE(std::isnan(erfinv(-2.0)));
  REQUIRE(std::isnan(erfinv(std::numeric_limits<double>::quiet_NaN())));
}
