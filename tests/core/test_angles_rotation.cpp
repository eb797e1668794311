#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"

using namespace dodge;

TEST_CASE("wrap_to_pi maps to (-pi, pi]") {
  REQUIRE(wrap_to_pi(0.0) == 0.0);
  REQUIRE(wrap_to_pi(kPi) == Approx(kPi));
  REQUIRE(wrap_to_pi(-kPi) == Approx(kPi));  // -pi is outside the half-open interval
  REQUIRE(wrap_to_pi(3.0 * kPi) == Approx(kPi));
  REQUIRE(wrap_to_pi(2.0 * kPi + 0.1) == Approx(0.1));
  REQUIRE(wrap_to_pi(-2.0 * kPi - 0.1) == Approx(-0.1));
  REQUIRE(wrap_to_pi(1e6) == Approx(std::remainder(1e6, 2.0 * kPi)).margin(1e-9));
  REQUIRE(std::isnan(wrap_to_pi(std::numeric_limits<double>::quiet_NaN())));
  for (double a = -50.0; a < 50.0; a += 0.173) {
    const double w = wrap_to_pi(a);
    REQUIRE(w > -kPi);
    REQUIRE(w <= kPi);
    REQUIRE(std::fabs(std::sin(w) - std::sin(a)) < 1e-12);
    REQUIRE(std::fabs(std::cos(w) - std::cos(a)) < 1e-12);
  }
}

TEST_CASE("angle_difference is the shortest signed turn") {
  REQUIRE(angle_difference(deg_to_rad(179.0), deg_to_rad(-179.0)) == Approx(deg_to_rad(-2.0)));
  REQUIRE(angle_difference(deg_to_rad(-179.0), deg_to_rad(179.0)) == Approx(deg_to_rad(2.0)));
  REQUIRE(angle_difference(0.3, 0.1) == Approx(0.2));
}

TEST_CASE("Euler angles follow the sign conventions of docs/design.md") {
  SECTION("roll > 0 puts the right side (-y) down") {
    const Eigen::Matrix3d r = rotation_from_euler({deg_to_rad(10.0), 0.0, 0.0});
    const Eigen::Vector3d right_w = r * Eigen::Vector3d(0, -1, 0);
    REQUIRE(right_w.z() < 0.0);
  }
  SECTION("pitch > 0 puts the nose (+x) down") {
    const Eigen::Matrix3d r = rotation_from_euler({0.0, deg_to_rad(10.0), 0.0});
    REQUIRE((r * Eigen::Vector3d::UnitX()).z() < 0.0);
  }
  SECTION("yaw > 0 turns the nose to the left (+y), counter-clockwise from above") {
    const Eigen::Matrix3d r = rotation_from_euler({0.0, 0.0, deg_to_rad(10.0)});
    REQUIRE((r * Eigen::Vector3d::UnitX()).y() > 0.0);
  }
}

TEST_CASE("quaternion <-> Z-Y-X Euler round trip", "[property]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> roll(-kPi, kPi), pitch(-1.5, 1.5), yaw(-kPi, kPi);
  for (int i = 0; i < 2000; ++i) {
    const EulerZyx e{roll(rng), pitch(rng), yaw(rng)};
    const Eigen::Quaterniond q = quaternion_from_euler(e);
    REQUIRE(is_unit_quaternion(q, 1e-12));
    REQUIRE((q.toRotationMatrix() - rotation_from_euler(e)).cwiseAbs().maxCoeff() < 1e-12);
    const EulerZyx back = euler_from_quaternion(q);
    REQUIRE(angle_difference(back.roll, e.roll) == Approx(0.0).margin(1e-9));
    REQUIRE(back.pitch == Approx(e.pitch).margin(1e-9));
    REQUIRE(angle_difference(back.yaw, e.yaw) == Approx(0.0).margin(1e-9));
  }
}

TEST_CASE("Euler extraction at gimbal lock gives the same rotation") {
  for (double pitch : {kPi / 2.0, -kPi / 2.0}) {
    const EulerZyx e{0.4, pitch, -1.1};
    const Eigen::Matrix3d r = rotation_from_euler(e);
    const EulerZyx back = euler_from_rotation(r);
    REQUIRE(back.roll == 0.0);
    REQUIRE((rotation_from_euler(back) - r).cwiseAbs().maxCoeff() < 1e-9);
  }
}

TEST_CASE("is_unit_quaternion rejects non-unit and non-finite quaternions") {
  REQUIRE(is_unit_quaternion(Eigen::Quaterniond::Identity()));
  REQUIRE(is_unit_quaternion(Eigen::Quaterniond(1.0 + 5e-7, 0, 0, 0)));
  REQUIRE_FALSE(is_unit_quaternion(Eigen::Quaterniond(1.0 + 2e-6, 0, 0, 0)));
  REQUIRE_FALSE(is_unit_quaternion(Eigen::Quaterniond(0, 0, 0, 0)));
  REQUIRE_FALSE(
      is_unit_quaternion(Eigen::Quaterniond(std::numeric_limits<double>::quiet_NaN(), 0, 0, 0)));
}
