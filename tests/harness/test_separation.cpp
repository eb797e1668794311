// The separation measure: exact distances to the ellipsoid, box and cylinder surfaces.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "dodge/world/separation.hpp"

using dodge::Vec3;
using namespace dodge::world;

namespace {

// Brute force: the nearest of a dense set of surface points, then a local refinement by
// coordinate search over the two surface angles. An upper bound on the true distance that is
// tight to ~1e-9 m.
double brute_force_ellipsoid(const Vec3& p, const Vec3& e) {
  const auto surface = [&](double th, double ph) {
    return Vec3(e.x() * std::sin(th) * std::cos(ph), e.y() * std::sin(th) * std::sin(ph),
                e.z() * std::cos(th));
  };
  double best = 1e300, bt = 0, bp = 0;
  const int n = 180;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j < 2 * n; ++j) {
      const double th = M_PI * i / n, ph = M_PI * j / n;
      const double d = (surface(th, ph) - p).norm();
      if (d < best) best = d, bt = th, bp = ph;
    }
  for (double step = M_PI / n; step > 1e-12; step *= 0.5)
    for (bool improved = true; improved;) {
      improved = false;
      for (const auto& [dt, dp] : {std::pair{step, 0.0}, {-step, 0.0}, {0.0, step}, {0.0, -step}}) {
        const double d = (surface(bt + dt, bp + dp) - p).norm();
        if (d < best) best = d, bt += dt, bp += dp, improved = true;
      }
    }
  return best;
}

}  // namespace

TEST_CASE("ellipsoid distance equals the sphere formula for equal semi-axes", "[separation]") {
  const Vec3 c(1, 2, 3);
  CHECK(distance_to_ellipsoid(Vec3(4, 2, 3), c, Vec3(1, 1, 1), 0.7) == Approx(2.0));
  CHECK(distance_to_ellipsoid(Vec3(1.2, 2, 3), c, Vec3(1, 1, 1), 0.0) == Approx(-0.8));
}

TEST_CASE("ellipsoid distance on the principal axes of the paper's human", "[separation]") {
  const Vec3 human(0.4, 0.4, 0.9), c = Vec3::Zero();
  CHECK(distance_to_ellipsoid(Vec3(1.0, 0, 0), c, human, 0) == Approx(0.6));
  CHECK(distance_to_ellipsoid(Vec3(0, -1.5, 0), c, human, 0) == Approx(1.1));
  CHECK(distance_to_ellipsoid(Vec3(0, 0, 2.0), c, human, 0) == Approx(1.1));
  // At the centre the nearest surface is 0.4 m away, sideways.
  CHECK(distance_to_ellipsoid(c, c, human, 0) == Approx(-0.4));
  // Just above the centre on the long axis: still the sides are nearest (not the top at 0.8).
  CHECK(distance_to_ellipsoid(Vec3(0, 0, 0.1), c, human, 0) < -0.39);
}

TEST_CASE("ellipsoid distance respects the yaw of an elongated ellipsoid", "[separation]") {
  const Vec3 e(1.0, 0.3, 0.5);
  CHECK(distance_to_ellipsoid(Vec3(2, 0, 0), Vec3::Zero(), e, 0.0) == Approx(1.0));
  CHECK(distance_to_ellipsoid(Vec3(2, 0, 0), Vec3::Zero(), e, M_PI / 2) == Approx(1.7));
}

TEST_CASE("ellipsoid distance matches brute force for points inside and outside",
          "[separation][property]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> axis(0.2, 1.5), coord(-2.5, 2.5);
  for (int trial = 0; trial < 60; ++trial) {
    const Vec3 e(axis(rng), axis(rng), axis(rng));
    Vec3 p(coord(rng), coord(rng), coord(rng));
    if (trial % 3 == 0) p = p.cwiseProduct(e) / 3.0;  // many points inside
    if (trial % 7 == 0) p.z() = 0.0;                  // on a principal plane
    const double exact = distance_to_ellipsoid(p, Vec3::Zero(), e, 0.0);
    const double brute = brute_force_ellipsoid(p, e);
    INFO("semi-axes " << e.transpose() << " point " << p.transpose());
    CHECK(std::abs(exact) == Approx(brute).margin(1e-7));
    const double level = p.cwiseQuotient(e).squaredNorm();
    CHECK((exact < 0) == (level < 1.0));
  }
}

TEST_CASE("box distance outside, on an edge, and inside", "[separation]") {
  const Vec3 c(0, 0, 1), size(2, 1, 2);
  CHECK(distance_to_box(Vec3(3, 0, 1), c, size, 0) == Approx(2.0));
  CHECK(distance_to_box(Vec3(2, 1.5, 1), c, size, 0) == Approx(std::sqrt(2.0)));
  CHECK(distance_to_box(Vec3(0.9, 0, 1), c, size, 0) == Approx(-0.1));
  // Rotated 90 degrees: the long edge now runs along y.
  CHECK(distance_to_box(Vec3(0, 3, 1), c, size, M_PI / 2) == Approx(2.0));
}

TEST_CASE("cylinder distance to the side, the top rim and inside", "[separation]") {
  const Vec3 c(1, 1, 1);
  CHECK(distance_to_cylinder(Vec3(2.5, 1, 1), c, 0.5, 2.0) == Approx(1.0));
  CHECK(distance_to_cylinder(Vec3(2.5, 1, 3), c, 0.5, 2.0) == Approx(std::sqrt(2.0)));
  CHECK(distance_to_cylinder(Vec3(1, 1, 3), c, 0.5, 2.0) == Approx(1.0));
  CHECK(distance_to_cylinder(Vec3(1.3, 1, 1), c, 0.5, 2.0) == Approx(-0.2));
}
