// Walkers follow their waypoint paths; the estimator's error has the size it reports.
#include <catch2/catch.hpp>

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/world/estimator.hpp"
#include "dodge/world/walker.hpp"

using namespace dodge;
using namespace dodge::world;

namespace {
WalkerSpec back_and_forth() {
  WalkerSpec w;
  w.waypoints = {Vec3(0, -2, 0.9), Vec3(0, 2, 0.9)};
  w.speed_mps = 1.0;
  w.turn_accel_mps2 = 0.0;  // the idealised walker: exact constant-speed positions below
  return w;
}
}  // namespace

TEST_CASE("a looping walker with two waypoints walks back and forth", "[walker]") {
  const Walker w(back_and_forth());
  CHECK(w.state_at(0.0).center.isApprox(Vec3(0, -2, 0.9)));
  CHECK(w.state_at(1.0).center.isApprox(Vec3(0, -1, 0.9)));
  CHECK(w.state_at(1.0).velocity.isApprox(Vec3(0, 1, 0)));
  CHECK(w.state_at(1.0).yaw_rad == Approx(M_PI / 2));
  CHECK(w.state_at(5.0).center.isApprox(Vec3(0, 1, 0.9)));
  CHECK(w.state_at(5.0).velocity.isApprox(Vec3(0, -1, 0)));
  CHECK(w.state_at(9.0).center.isApprox(Vec3(0, -1, 0.9)));  // one full lap is 8 m
}

TEST_CASE("a walker waits for its start delay and stops at the end without loop", "[walker]") {
  WalkerSpec spec = back_and_forth();
  spec.loop = false;
  spec.start_delay_s = 2.0;
  const Walker w(spec);
  CHECK(w.state_at(1.9).center.isApprox(Vec3(0, -2, 0.9)));
  CHECK(w.state_at(1.9).velocity.isZero());
  CHECK(w.state_at(4.0).center.isApprox(Vec3(0, 0, 0.9)));
  CHECK(w.state_at(10.0).center.isApprox(Vec3(0, 2, 0.9)));
  CHECK(w.state_at(10.0).velocity.isZero());
}

TEST_CASE("a walker on a polygon closes the loop", "[walker]") {
  WalkerSpec spec;
  spec.waypoints = {Vec3(0, 0, 1), Vec3(3, 0, 1), Vec3(3, 4, 1)};  // 3 + 4 + 5 = 12 m
  spec.speed_mps = 2.0;
  spec.turn_accel_mps2 = 0.0;
  const Walker w(spec);
  CHECK(w.state_at(2.5).center.isApprox(Vec3(3, 2, 1)));
  CHECK(w.state_at(5.0).center.isApprox(Vec3(3 - 0.6 * 3, 4 - 0.8 * 3, 1)));
  CHECK(w.state_at(6.0).center.isApprox(Vec3(0, 0, 1), 1e-9));
}

TEST_CASE("a walker with a turning acceleration stops at each waypoint and starts again",
          "[walker]") {
  WalkerSpec spec = back_and_forth();  // 4 m legs at 1 m/s
  spec.turn_accel_mps2 = 0.5;          // ramps of 2 s over 1 m: a leg takes 2 + 2 + 2 = 6 s
  const Walker w(spec);
  CHECK(w.path_duration_s() == Approx(12.0));
  // Speeding up: s = a t^2 / 2, v = a t.
  CHECK(w.state_at(1.0).center.isApprox(Vec3(0, -2 + 0.25, 0.9)));
  CHECK(w.state_at(1.0).velocity.isApprox(Vec3(0, 0.5, 0)));
  // Cruising, then braking to a stand exactly at the far waypoint.
  CHECK(w.state_at(3.0).center.isApprox(Vec3(0, 0, 0.9)));
  CHECK(w.state_at(3.0).velocity.isApprox(Vec3(0, 1, 0)));
  CHECK(w.state_at(5.0).center.isApprox(Vec3(0, 2 - 0.25, 0.9)));
  CHECK(w.state_at(5.0).velocity.isApprox(Vec3(0, 0.5, 0)));
  CHECK(w.state_at(6.0).center.isApprox(Vec3(0, 2, 0.9)));
  CHECK(w.state_at(6.0).velocity.norm() == Approx(0.0).margin(1e-12));
  // Back the other way; one lap later the same state.
  CHECK(w.state_at(7.0).velocity.isApprox(Vec3(0, -0.5, 0)));
  CHECK(w.state_at(13.0).center.isApprox(w.state_at(1.0).center));
}

TEST_CASE("a walker's velocity is continuous and integrates to its position", "[walker]") {
  for (const double accel : {0.3, 1.5, 3.0}) {  // 0.3: 4 m legs too short to reach 1.2 m/s
    WalkerSpec spec = back_and_forth();
    spec.turn_accel_mps2 = accel;
    spec.start_delay_s = 0.5;
    spec.speed_mps = 1.2;
    const Walker w(spec);
    const double dt = 1e-3;
    Vec3 integrated = w.state_at(0.0).center;
    double max_speed = 0.0, max_jump = 0.0;
    for (int k = 0; k < 20000; ++k) {  // 20 s: several laps
      const WalkerState a = w.state_at(k * dt), b = w.state_at((k + 1) * dt);
      integrated += 0.5 * (a.velocity + b.velocity) * dt;  // trapezoid rule
      max_speed = std::max(max_speed, a.velocity.norm());
      max_jump = std::max(max_jump, (b.velocity - a.velocity).norm());
    }
    INFO("turn_accel_mps2 " << accel);
    CHECK((integrated - w.state_at(20000 * dt).center).norm() < 1e-6);
    CHECK(max_speed <= 1.2 + 1e-12);
    CHECK(max_jump <= accel * dt * (1 + 1e-9));  // never faster than the acceleration
  }
}

TEST_CASE("walker specs are validated", "[walker]") {
  WalkerSpec spec = back_and_forth();
  SECTION("no waypoints") { spec.waypoints.clear(); }
  SECTION("zero speed") { spec.speed_mps = 0.0; }
  SECTION("negative semi-axis") { spec.semi_axes.z() = -1.0; }
  SECTION("negative delay") { spec.start_delay_s = -1.0; }
  SECTION("negative acceleration") { spec.turn_accel_mps2 = -1.0; }
  SECTION("non-finite acceleration") { spec.turn_accel_mps2 = std::nan(""); }
  CHECK_THROWS_AS(Walker(spec), std::invalid_argument);
}

TEST_CASE("estimator error has the reported covariance and its correlation time",
          "[estimator][property]") {
  EstimatorParams p;
  p.correlation_time_s = 0.5;
  Estimator est(p, 11);
  StateVector truth = StateVector::Zero();
  truth[kPz] = 1.0;
  const int n = 60000;  // 1000 s at 60 Hz
  double sum_px2 = 0, sum_vy2 = 0, sum_yaw2 = 0, lag_px = 0;
  StateCovariance reported;
  const int lag = 30;  // 0.5 s
  std::vector<double> hist(lag, 0.0);
  for (int i = 0; i < n; ++i) {
    const Estimate e = est.estimate(i / 60.0, truth);
    const double ex = e.state.x[kPx];
    sum_px2 += ex * ex;
    sum_vy2 += e.state.x[kVy] * e.state.x[kVy];
    sum_yaw2 += e.state.x[kPsi] * e.state.x[kPsi];
    if (i >= lag) lag_px += ex * hist[i % lag];
    hist[i % lag] = ex;
    reported = e.state.gamma;
    // The pose is the same estimate as the state.
    REQUIRE(e.pose.p_w == e.state.x.segment<3>(kPx));
    REQUIRE(e.pose.sigma_p_w == e.state.gamma.block<3, 3>(0, 0));
  }
  CHECK(std::sqrt(sum_px2 / n) == Approx(0.04).epsilon(0.1));
  CHECK(std::sqrt(sum_vy2 / n) == Approx(0.05).epsilon(0.1));
  CHECK(std::sqrt(sum_yaw2 / n) == Approx(deg_to_rad(0.5)).epsilon(0.1));
  CHECK(reported(kPx, kPx) == Approx(0.04 * 0.04));
  CHECK(reported(kVz, kVz) == Approx(0.05 * 0.05));
  CHECK(lag_px / (n - lag) / (sum_px2 / n) == Approx(std::exp(-1.0)).margin(0.08));
}

TEST_CASE("estimator is deterministic, repeats itself at the same time and refuses to go back",
          "[estimator]") {
  StateVector truth = StateVector::Zero();
  Estimator a(EstimatorParams{}, 3), b(EstimatorParams{}, 3);
  const Estimate a1 = a.estimate(0.1, truth), b1 = b.estimate(0.1, truth);
  CHECK(a1.state.x == b1.state.x);
  CHECK(a.estimate(0.1, truth).state.x == a1.state.x);
  CHECK(a.estimate(0.2, truth).state.x != a1.state.x);
  CHECK_THROWS_WITH(a.estimate(0.15, truth), Catch::Contains("backwards"));
  CHECK(is_unit_quaternion(a1.pose.q_wb));
}

TEST_CASE("a noise-free estimator reports the truth with a positive-definite covariance",
          "[estimator]") {
  EstimatorParams p;
  p.sigma_p_m = p.sigma_v_mps = p.sigma_angle_deg = 0.0;
  Estimator est(p, 1);
  StateVector truth;
  truth << 1, 2, 3, 0.1, 0.2, 0.3, 0.01, -0.02, 0.5;
  const Estimate e = est.estimate(1.0, truth);
  CHECK(e.state.x == truth);
  CHECK((e.state.gamma.diagonal().array() > 0).all());
}
