// The yaw reference psi_bar of eq. 17 (erratum 4) per stage: yaw_reference.hpp.
#include <catch2/catch.hpp>
#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/plan/yaw_reference.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
StateVector state_at(const Vec3& p, const Vec3& v) {
  StateVector x = StateVector::Zero();
  x.segment<3>(kPx) = p;
  x.segment<3>(kVx) = v;
  return x;
}
YawReferenceHistory previous(double psi) {
  YawReferenceHistory h;
  h.valid = true;
  h.previous = psi;
  h.current_yaw = 2.0;  // never the answer below while a previous reference exists
  return h;
}
}  // namespace

TEST_CASE("psi_bar follows the plan's velocity away from the goal and holds near it", "[plan]") {
  const MpcParams params;  // hold within 1 m, velocity above 0.2 m/s
  Goal goal;
  goal.p_w = Vec3(8.0, 0.0, 1.2);
  SECTION("far from the goal: the direction of motion, whatever came before") {
    CHECK(yaw_reference(params, state_at(Vec3(3.0, 0.0, 1.2), Vec3(0.0, 1.0, 0.0)), goal,
                        previous(0.3)) == Approx(kPi / 2));
  }
  SECTION("far and slow: the bearing to the goal") {
    CHECK(yaw_reference(params, state_at(Vec3(8.0, -3.0, 1.2), Vec3(0.05, 0.0, 0.0)), goal,
                        previous(0.3)) == Approx(kPi / 2));
  }
  SECTION("just past the goal, backing toward it: the previous reference, not a half turn") {
    // Velocity -x (psi 180 deg) 0.3 m past the goal and 0.6 m above it (lab seed 58).
    const StateVector x = state_at(Vec3(8.3, 0.1, 1.8), Vec3(-0.4, 0.0, -0.2));
    CHECK(yaw_reference(params, x, goal, previous(-0.18)) == Approx(-0.18));
    MpcParams no_hold = params;
    no_hold.yaw_reference_hold_goal_distance_m = 0.0;  // the rule before the hold
    CHECK(std::fabs(yaw_reference(no_hold, x, goal, previous(-0.18))) == Approx(kPi));
  }
  SECTION("near the goal: a goal yaw wins, and without history the current yaw") {
    const StateVector x = state_at(Vec3(7.5, 0.5, 1.2), Vec3(1.0, -1.0, 0.0));
    Goal with_yaw = goal;
    with_yaw.has_yaw = true;
    with_yaw.yaw = 1.0;
    CHECK(yaw_reference(params, x, with_yaw, previous(-0.5)) == Approx(1.0));
    YawReferenceHistory none;
    none.current_yaw = -2.5;
    CHECK(yaw_reference(params, x, goal, none) == Approx(-2.5));
  }
  SECTION("the result is wrapped to (-pi, pi]") {
    const double psi = yaw_reference(params, state_at(Vec3(8.1, 0.0, 1.2), Vec3::Zero()), goal,
                                     previous(3.0 * kPi / 2));
    CHECK(psi == Approx(-kPi / 2));
  }
}
