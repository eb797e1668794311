// Chance constraint of erratum 3, FOV half-spaces of eq. 16, covariance propagation of eq. 18.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dodge/math/erfinv.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/fov.hpp"
#include "dodge/plan/uncertainty.hpp"
#include "plan_test_support.hpp"

using namespace dodge;
using namespace dodge::plan;

TEST_CASE("the inflated ellipsoid is the unit sphere in q-space", "[plan]") {
  const Vec3 axes(0.6, 0.3, 0.9);
  const double r = 0.4, yaw = 0.7;
  const Mat3 s = ellipsoid_sqrt_shape(axes, yaw, r);
  const Vec3 a_axis(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 b_axis(-std::sin(yaw), std::cos(yaw), 0.0);
  REQUIRE((s * a_axis * (0.6 + r)).norm() == Approx(1.0).epsilon(1e-12));
  REQUIRE((s * b_axis * (0.3 + r)).norm() == Approx(1.0).epsilon(1e-12));
  REQUIRE((s * Vec3::UnitZ() * (0.9 + r)).norm() == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("chance constraint gradient is exact", "[plan]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const double c = erfinv(1.0 - 2.0 * 0.03);
  for (int trial = 0; trial < 100; ++trial) {
    const Mat3 s = ellipsoid_sqrt_shape(Vec3(0.3 + 0.5 * std::fabs(u(rng)), 0.3, 0.8), u(rng), 0.4);
    const Mat3 sigma = test::random_covariance(rng, 0.02, 0.3);
    const Vec3 po(u(rng), u(rng), u(rng));
    const Vec3 p = po + Vec3(u(rng), u(rng), u(rng)) * 1.5;
    const ChanceConstraintValue v = evaluate_chance_constraint(p, po, s, sigma, c);
    const double h = 1e-6;
    for (int j = 0; j < 3; ++j) {
      Vec3 pp = p, pm = p;
      pp[j] += h;
      pm[j] -= h;
      const double fd = (evaluate_chance_constraint(pp, po, s, sigma, c).g -
                         evaluate_chance_constraint(pm, po, s, sigma, c).g) / (2 * h);
      REQUIRE(fd == Approx(v.gradient[j]).margin(1e-6));
    }
  }
}

// Moves p along the ray from the obstacle centre until g(p) = 0 (bisection on the distance).
static Vec3 boundary_point(const Vec3& po, const Vec3& dir, const Mat3& s, const Mat3& sigma,
                           double c) {
  double lo = 0.0, hi = 50.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (evaluate_chance_constraint(po + mid * dir, po, s, sigma, c).g < 0.0) lo = mid; else hi = mid;
  }
  return po + hi * dir;
}

TEST_CASE("Monte Carlo: on the constraint's boundary the collision frequency is at most delta "
          "and not absurdly below it", "[plan][property]") {
  const double delta = 0.03;
  const double c = erfinv(1.0 - 2.0 * delta);
  const double r = 0.4;
  const int samples = 100000;
  // 99.9 % one-sided binomial margin: z = 3.09.
  const double upper = delta + 3.09 * std::sqrt(delta * (1.0 - delta) / samples);
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int scenario = 0; scenario < 12; ++scenario) {
    const Vec3 axes(0.2 + 0.6 * u01(rng), 0.2 + 0.6 * u01(rng), 0.3 + 0.7 * u01(rng));
    const double yaw = 6.0 * u01(rng);
    const Vec3 po(u01(rng), u01(rng), 1.0 + u01(rng));
    const Mat3 sigma_mav = test::random_covariance(rng, 0.02, 0.15);
    const Mat3 sigma_obs = test::random_covariance(rng, 0.02, 0.2);
    const Mat3 s = ellipsoid_sqrt_shape(axes, yaw, r);
    const Vec3 dir = Vec3(n01(rng), n01(rng), 0.5 * n01(rng)).normalized();
    const Vec3 p = boundary_point(po, dir, s, sigma_mav + sigma_obs, c);
    REQUIRE(std::fabs(evaluate_chance_constraint(p, po, s, sigma_mav + sigma_obs, c).g) < 1e-9);
    const Eigen::LLT<Mat3> l_mav(sigma_mav), l_obs(sigma_obs);
    const Mat3 lm = l_mav.matrixL(), lo = l_obs.matrixL();
    const Mat3 omega = s * s;
    int collisions = 0;
    for (int i = 0; i < samples; ++i) {
      const Vec3 pm = p + lm * Vec3(n01(rng), n01(rng), n01(rng));
      const Vec3 pob = po + lo * Vec3(n01(rng), n01(rng), n01(rng));
      const Vec3 d = pm - pob;
      if (d.dot(omega * d) <= 1.0) ++collisions;
    }
    const double freq = static_cast<double>(collisions) / samples;
    INFO("scenario " << scenario << " frequency " << freq << " bound " << upper);
    CHECK(freq <= upper);
    CHECK(freq >= delta / 20.0);
  }
}

TEST_CASE("FOV half-spaces: the camera axis is inside, behind and beside are outside", "[plan]") {
  FovParams fov;
  fov.free_radius_m = 0.0;  // the paper's pyramid, apex at the camera
  const Vec3 apex(1.0, 2.0, 1.5);
  const double yaw = 0.8;
  const Mat3 r = rotation_from_euler(EulerZyx{0.0, 0.0, yaw});
  const FovHalfSpaces h = fov_half_spaces(apex, r, fov);
  const Vec3 forward(std::cos(yaw), std::sin(yaw), 0.0);
  const Vec3 left(-std::sin(yaw), std::cos(yaw), 0.0);
  REQUIRE(fov_margin(h, apex + 2.0 * forward) > 0.5);
  REQUIRE(fov_margin(h, apex - 0.5 * forward) < 0.0);
  REQUIRE(fov_margin(h, apex + 6.0 * forward) == Approx(-1.0).margin(1e-12));
  // On the left edge of the 87 deg pyramid.
  const double t = std::tan(fov.half_angle_horizontal_rad);
  REQUIRE(fov_margin(h, apex + forward + (t - 1e-3) * left) > 0.0);
  REQUIRE(fov_margin(h, apex + forward + (t + 1e-3) * left) < 0.0);
  const double tv = std::tan(fov.half_angle_vertical_rad);
  REQUIRE(fov_margin(h, apex + forward + Vec3(0, 0, tv - 1e-3)) > 0.0);
  REQUIRE(fov_margin(h, apex + forward - Vec3(0, 0, tv + 1e-3)) < 0.0);
  // The apex is on every side plane.
  REQUIRE(fov_margin(h, apex) == Approx(0.0).margin(1e-12));
  // With the free radius, the MAV's own ball around the camera is inside.
  fov.free_radius_m = 0.4;
  const FovHalfSpaces hr = fov_half_spaces(apex, r, fov);
  for (const Vec3& d : {Vec3(Vec3::UnitZ()), Vec3(-Vec3::UnitZ()), Vec3(-forward), left, Vec3(-left)})
    REQUIRE(fov_margin(hr, apex + 0.399 * d) > 0.0);
  REQUIRE(fov_margin(hr, apex - 0.5 * Vec3::UnitZ()) < 0.0);
}

TEST_CASE("uncertainty propagation grows the position covariance along the plan (eq. 18)",
          "[plan]") {
  MpcParams params;
  const StateCovariance w = process_noise(params);
  StateVector x = StateVector::Zero();
  x[kVx] = 1.0;
  StateJacobian a;
  InputJacobian b;
  rk4_step_with_sensitivities(x, InputVector::Zero(), params.dt_s, 2, params.model, &a, &b);
  StateCovariance gamma = StateCovariance::Identity() * 1e-4;
  double previous = gamma(0, 0);
  for (int k = 0; k < 25; ++k) {
    const StateCovariance next = propagate_covariance(a, gamma, w);
    REQUIRE((next - (a * gamma * a.transpose() + w)).cwiseAbs().maxCoeff() < 1e-15);
    REQUIRE(next == next.transpose());
    REQUIRE(next(0, 0) > previous);
    previous = next(0, 0);
    gamma = next;
  }
}
