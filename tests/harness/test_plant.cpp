// The 1 kHz plant: exact where the model is linear, fourth order where it is not, deterministic
// per seed, and honest about commands it saturates or rejects.
#include <catch2/catch.hpp>

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/world/plant.hpp"

using dodge::InputVector;
using dodge::StateVector;
using namespace dodge;
using dodge::world::CommandResult;
using dodge::world::Plant;
using dodge::world::PlantParams;

namespace {

PlantParams calm() {
  PlantParams p;
  p.gusts.accel_sigma_mps2.setZero();
  return p;
}

StateVector hover_at(double x, double y, double z) {
  StateVector s = StateVector::Zero();
  s[kPx] = x;
  s[kPy] = y;
  s[kPz] = z;
  return s;
}

InputVector command(double phi, double theta, double vz, double psi_rate) {
  InputVector u;
  u << phi, theta, vz, psi_rate;
  return u;
}

}  // namespace

TEST_CASE("plant hovers in place without command or gusts", "[plant]") {
  Plant plant(calm(), hover_at(1, 2, 1.5), 1);
  plant.advance_to(2.0);
  CHECK(plant.counters().steps == 2000);
  CHECK(plant.time() == Approx(2.0));
  CHECK(plant.state() == hover_at(1, 2, 1.5));
}

TEST_CASE("plant matches the closed-form response of the first-order channels", "[plant]") {
  const PlantParams p = calm();
  Plant plant(p, hover_at(0, 0, 1), 1);
  const double phi_c = deg_to_rad(5), vz_c = 0.5, yaw_rate = deg_to_rad(30);
  REQUIRE(plant.set_command(command(phi_c, 0, vz_c, yaw_rate)) == CommandResult::Applied);
  plant.advance_to(0.7);
  const double t = 0.7;
  const auto first_order = [t](double gain, double tau, double cmd) {
    return gain * cmd * (1.0 - std::exp(-t / tau));
  };
  CHECK(plant.state()[kPhi] ==
        Approx(first_order(p.model.k_phi, p.model.tau_phi, phi_c)).epsilon(1e-9));
  CHECK(plant.state()[kVz] ==
        Approx(first_order(p.model.k_vz, p.model.tau_vz, vz_c)).epsilon(1e-9));
  CHECK(plant.state()[kPsi] == Approx(yaw_rate * t).epsilon(1e-12));
  CHECK(plant.state()[kTheta] == 0.0);
}

TEST_CASE("constant pitch settles at the drag-limited forward speed", "[plant]") {
  const PlantParams p = calm();
  Plant plant(p, hover_at(0, 0, 1), 1);
  const double theta_c = deg_to_rad(8);
  plant.set_command(command(0, theta_c, 0, 0));
  plant.advance_to(40.0);
  const double expected = p.model.gravity * std::tan(p.model.k_theta * theta_c) / p.model.k_drag_x;
  CHECK(plant.state()[kVx] == Approx(expected).epsilon(1e-4));
  CHECK(std::abs(plant.state()[kVy]) < 1e-12);
  CHECK(plant.state()[kPx] > 0.0);
}

TEST_CASE("RK4 at 1 kHz converges with fourth order on the coupled nonlinear model", "[plant]") {
  // Yawing while tilted couples every channel through the trigonometric terms.
  const auto run = [](double rate_hz) {
    PlantParams p = calm();
    p.rate_hz = rate_hz;
    StateVector x0 = hover_at(0, 0, 1);
    x0[kPsi] = 0.3;
    Plant plant(p, x0, 1);
    plant.set_command(command(deg_to_rad(10), deg_to_rad(-9), 0.4, deg_to_rad(80)));
    plant.advance_to(1.0);
    return plant.state();
  };
  const StateVector reference = run(16000.0);
  const double e_1k = (run(1000.0) - reference).norm();
  const double e_500 = (run(500.0) - reference).norm();
  CHECK(e_1k < 1e-9);
  // Halving the step divides the error by about 2^4 = 16.
  CHECK(e_500 / e_1k == Approx(16.0).epsilon(0.25));
}

TEST_CASE("commands are held from one set_command to the next", "[plant]") {
  Plant plant(calm(), hover_at(0, 0, 1), 1);
  plant.advance_to(0.5);
  CHECK(plant.state()[kPhi] == 0.0);
  plant.set_command(command(deg_to_rad(6), 0, 0, 0));
  const double phi_before = plant.state()[kPhi];
  CHECK(phi_before == 0.0);  // no effect before the next step
  plant.step();
  const double phi_1 = plant.state()[kPhi];
  CHECK(phi_1 > 0.0);
  plant.advance_to(1.5);
  CHECK(plant.applied_command()[kPhiCmd] == deg_to_rad(6));
}

TEST_CASE("out-of-limit commands are saturated and counted, non-finite ones rejected", "[plant]") {
  Plant plant(calm(), hover_at(0, 0, 1), 1);
  const BebopLimits& lim = plant.params().limits;

  SECTION("saturation applies the limit and says so") {
    CHECK(plant.set_command(command(deg_to_rad(20), -deg_to_rad(40), 3.0, -10.0)) ==
          CommandResult::Saturated);
    CHECK(plant.applied_command()[kPhiCmd] == lim.max_tilt_rad);
    CHECK(plant.applied_command()[kThetaCmd] == -lim.max_tilt_rad);
    CHECK(plant.applied_command()[kVzCmd] == lim.max_vz_cmd_mps);
    CHECK(plant.applied_command()[kPsiRateCmd] == -lim.max_yaw_rate_rad_s);
    CHECK(plant.counters().saturated_commands == 1);
  }
  SECTION("a NaN command is rejected and the previous command is held") {
    const InputVector good = command(0.05, -0.02, 0.1, 0.2);
    REQUIRE(plant.set_command(good) == CommandResult::Applied);
    CHECK(plant.set_command(command(std::nan(""), 0, 0, 0)) == CommandResult::Rejected);
    CHECK(plant.applied_command() == good);
    CHECK(plant.counters().rejected_commands == 1);
    CHECK(plant.counters().commands == 2);
  }
}

TEST_CASE("plant rejects invalid construction", "[plant]") {
  PlantParams p = calm();
  SECTION("rate") {
    p.rate_hz = 0.0;
    CHECK_THROWS_WITH(Plant(p, hover_at(0, 0, 1), 1), Catch::Contains("rate_hz"));
  }
  SECTION("state") {
    StateVector x = hover_at(0, 0, 1);
    x[kVx] = std::nan("");
    CHECK_THROWS_WITH(Plant(p, x, 1), Catch::Contains("initial state"));
  }
  SECTION("gusts") {
    p.gusts.accel_sigma_mps2.x() = -1.0;
    CHECK_THROWS_WITH(Plant(p, hover_at(0, 0, 1), 1), Catch::Contains("gust"));
  }
}

TEST_CASE("plant is deterministic per seed and gusts differ across seeds", "[plant]") {
  const auto run = [](std::uint64_t seed) {
    Plant plant(PlantParams{}, hover_at(0, 0, 1), seed);
    plant.set_command(command(0.02, 0.05, 0, 0.1));
    plant.advance_to(3.0);
    return plant.state();
  };
  const StateVector a = run(42), b = run(42), c = run(43);
  CHECK(a == b);  // bit-identical
  CHECK((a - c).norm() > 1e-6);
}

TEST_CASE("gusts have the configured stationary size and correlation time", "[plant][property]") {
  PlantParams p;
  p.gusts.accel_sigma_mps2 = Vec3(0.5, 0.2, 0.0);
  p.gusts.correlation_time_s = 0.2;
  Plant plant(p, hover_at(0, 0, 1), 7);
  const int n = 200000;  // 200 s, 1000 correlation times
  const int lag = 200;   // one correlation time
  double sx = 0, sxx = 0, syy = 0, sz = 0, lagged = 0;
  std::vector<double> history(lag, 0.0);
  for (int i = 0; i < n; ++i) {
    plant.step();
    const Vec3 g = plant.gust_accel();
    sx += g.x();
    sxx += g.x() * g.x();
    syy += g.y() * g.y();
    sz += std::abs(g.z());
    if (i >= lag) lagged += g.x() * history[i % lag];
    history[i % lag] = g.x();
  }
  const double var_x = sxx / n - (sx / n) * (sx / n);
  CHECK(std::sqrt(var_x) == Approx(0.5).epsilon(0.1));
  CHECK(std::sqrt(syy / n) == Approx(0.2).epsilon(0.1));
  CHECK(sz == 0.0);
  // Autocorrelation at one correlation time is exp(-1).
  CHECK(lagged / (n - lag) / var_x == Approx(std::exp(-1.0)).margin(0.08));
}
