// The logistic collision potential of eq. 15: its level set at r_o (J = Q/2), the ellipsoidal
// variant's axes, and its gradient against central differences.
#include <catch2/catch.hpp>

#include <cmath>

#include "dodge/plan/stage_cost.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
constexpr double kWeight = 4.0, kLambda = 4.0;

double cost_at(const Vec3& p, const Vec3& centre, double radius, double vertical_scale) {
  return logistic_collision_cost(p, centre, kWeight, kLambda, radius, vertical_scale).value;
}
}  // namespace

TEST_CASE("eq. 15: the paper's potential is Q/2 on the sphere of radius r_o", "[plan][cost]") {
  const Vec3 centre(1.0, -2.0, 0.9);
  const double r_o = 2.2;
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(1, -1, 2).normalized()})
    CHECK(cost_at(centre + r_o * dir, centre, r_o, 1.0) == Approx(kWeight / 2));
  CHECK(cost_at(centre, centre, r_o, 1.0) > 0.99 * kWeight);  // bounded, and near Q inside
  CHECK(cost_at(centre + Vec3(0, 0, 4.0), centre, r_o, 1.0) < 0.01 * kWeight);
}

TEST_CASE("the ellipsoidal potential is Q/2 on the inflated ellipsoid grown by the margin",
          "[plan][cost]") {
  // A person's predicted semi-axes (0.72, 0.69, 1.47), MAV radius 0.4, margin 0.3: what
  // CcMpc::setup_problem derives with collision_potential_ellipsoid.
  const double horizontal = 0.72 + 0.4, vertical = 1.47 + 0.4, margin = 0.3;
  const double r_o = horizontal + margin, scale = horizontal / vertical;
  const Vec3 centre(3.0, 0.5, 0.9);
  CHECK(cost_at(centre + Vec3(r_o, 0, 0), centre, r_o, scale) == Approx(kWeight / 2));
  CHECK(cost_at(centre + Vec3(0, -r_o, 0), centre, r_o, scale) == Approx(kWeight / 2));
  // Vertically the level set is the inflated half-height grown in the same proportion.
  const double top = vertical * r_o / horizontal;
  CHECK(cost_at(centre + Vec3(0, 0, top), centre, r_o, scale) == Approx(kWeight / 2));
  // Beside the person at cruise height, 1.6 m from its axis: the sphere (r_o from the largest,
  // vertical semi-axis) still charges more than Q/2, the ellipsoid less.
  const Vec3 beside = centre + Vec3(1.6, 0.0, 0.3);
  CHECK(cost_at(beside, centre, 1.47 + 0.4 + margin, 1.0) > 0.5 * kWeight);
  CHECK(cost_at(beside, centre, r_o, scale) < 0.5 * kWeight);
}

TEST_CASE("the potential's gradient matches central differences", "[plan][cost]") {
  const Vec3 centre(0.5, 0.2, 1.0);
  for (const double scale : {1.0, 0.6}) {
    for (const Vec3& p : {Vec3(1.4, 0.9, 1.3), Vec3(-0.3, 0.1, 2.5), Vec3(0.6, 0.2, 0.2)}) {
      const LogisticCost c = logistic_collision_cost(p, centre, kWeight, kLambda, 1.5, scale);
      const double h = 1e-6;
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = Vec3::Unit(i) * h;
        const double numeric =
            (cost_at(p + e, centre, 1.5, scale) - cost_at(p - e, centre, 1.5, scale)) / (2 * h);
        INFO("scale " << scale << " axis " << i);
        CHECK(c.gradient[i] == Approx(numeric).margin(1e-7));
      }
      // The Gauss-Newton Hessian of J = rho^2: grad grad^T / (2 J).
      CHECK((c.gauss_newton_hessian - c.gradient * c.gradient.transpose() / (2 * c.value))
                .norm() < 1e-12);
    }
  }
}
