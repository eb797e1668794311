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
  SECTION("a goal to look toward (a route's waypoint): its bearing, whatever the motion") {
    Goal waypoint = goal;
    waypoint.p_w = Vec3(4.0, 1.5, 1.2);
    waypoint.look_toward = true;
    // Moving north along a wall, the door 1.5 m to the east-north-east.
    const StateVector x = state_at(Vec3(2.5, 0.0, 1.2), Vec3(0.0, 1.0, 0.0));
    CHECK(yaw_reference(params, x, waypoint, previous(0.3)) == Approx(std::atan2(1.5, 1.5)));
    waypoint.look_toward = false;  // the motion's direction, as for any goal
    CHECK(yaw_reference(params, x, waypoint, previous(0.3)) == Approx(kPi / 2));
    // Within the hold distance the hold still wins.
    waypoint.look_toward = true;
    CHECK(yaw_reference(params, state_at(Vec3(3.5, 1.2, 1.2), Vec3(0.0, 1.0, 0.0)), waypoint,
                        previous(0.3)) == Approx(0.3));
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

namespace {
PredictedObstacle obstacle_at(const Vec3& p, bool dynamic) {
  PredictedObstacle o;
  o.dynamic = dynamic;
  o.semi_axes = Vec3(0.35, 0.35, 0.8);
  o.num_stages = kMaxHorizon;
  o.dt_s = 0.06;
  for (int k = 0; k <= kMaxHorizon; ++k) {
    o.p_w[k] = p;
    o.sigma_p_w[k] = Mat3::Identity() * 0.01;
  }
  return o;
}
MpcParams look_at_params() {
  MpcParams p;
  p.yaw_look_at_max_offset_rad = deg_to_rad(30.0);
  p.yaw_look_at_near_m = 2.0;
  p.yaw_look_at_far_m = 4.0;
  return p;
}
}  // namespace

TEST_CASE("psi_bar turns toward the nearest dynamic obstacle, limited and faded", "[plan]") {
  const MpcParams params = look_at_params();
  Goal goal;
  goal.p_w = Vec3(8.0, 0.0, 1.2);
  const StateVector x = state_at(Vec3(2.0, 0.0, 1.2), Vec3(1.0, 0.0, 0.0));  // motion along +x
  SECTION("off by default: eq. 17's direction of motion whatever the obstacle") {
    const Vec3 walker(3.0, -1.0, 0.9);
    CHECK(look_at_offset(MpcParams{}, 0.0, x.segment<3>(kPx), walker) == 0.0);
    CHECK(yaw_reference(MpcParams{}, x, goal, previous(0.3), &walker) == 0.0);
  }
  SECTION("a bearing within the limit is looked at exactly") {
    const Vec3 walker(3.0, -std::tan(deg_to_rad(20.0)), 0.9);  // 20 deg right, 1.06 m away
    CHECK(yaw_reference(params, x, goal, previous(0.3), &walker) == Approx(deg_to_rad(-20.0)));
  }
  SECTION("a bearing beyond the limit is clamped to it, on either side") {
    const Vec3 right(2.0, -1.5, 0.9), left(2.0, 1.5, 0.9);  // abeam, 1.5 m
    CHECK(yaw_reference(params, x, goal, previous(0.3), &right) == Approx(deg_to_rad(-30.0)));
    CHECK(yaw_reference(params, x, goal, previous(0.3), &left) == Approx(deg_to_rad(30.0)));
  }
  SECTION("the offset fades from near to far and is zero beyond far") {
    const Vec3 mid(2.0, -3.0, 0.9), far(2.0, -4.5, 0.9);  // abeam at 3 m and 4.5 m
    CHECK(look_at_offset(params, 0.0, x.segment<3>(kPx), mid) == Approx(deg_to_rad(-15.0)));
    CHECK(look_at_offset(params, 0.0, x.segment<3>(kPx), far) == 0.0);
  }
  SECTION("the offset wraps: a walker behind-left from a reference near 180 deg") {
    const double psi = deg_to_rad(170.0);
    const Vec3 walker(2.0 - 1.0, -std::tan(deg_to_rad(20.0)) * 1.0, 0.9);  // bearing -160 deg
    CHECK(look_at_offset(params, psi, x.segment<3>(kPx), walker) == Approx(deg_to_rad(30.0)));
  }
  SECTION("within the goal's hold distance the hold wins") {
    const StateVector near_goal = state_at(Vec3(7.5, 0.0, 1.2), Vec3(1.0, 0.0, 0.0));
    const Vec3 walker(7.5, -1.0, 0.9);
    CHECK(yaw_reference(params, near_goal, goal, previous(0.3), &walker) == Approx(0.3));
  }
}

TEST_CASE("the look-at target is the horizontally nearest dynamic obstacle at the stage",
          "[plan]") {
  const MpcParams params = look_at_params();
  PredictedObstacleList list;
  list.push_back(obstacle_at(Vec3(3.0, 0.0, 0.9), false));   // static, nearest: ignored
  list.push_back(obstacle_at(Vec3(4.0, 2.0, 0.9), true));
  list.push_back(obstacle_at(Vec3(2.0, -2.5, 0.9), true));   // nearest dynamic
  const Vec3 mav(2.0, 0.0, 2.5);  // height does not count
  const Vec3* target = nearest_dynamic_obstacle(params, list, 5, mav);
  REQUIRE(target != nullptr);
  CHECK(target->isApprox(Vec3(2.0, -2.5, 0.9)));
  list[2].p_w[5] = Vec3(9.0, -9.0, 0.9);  // the stage's own prediction decides
  target = nearest_dynamic_obstacle(params, list, 5, mav);
  REQUIRE(target != nullptr);
  CHECK(target->isApprox(Vec3(4.0, 2.0, 0.9)));
  CHECK(nearest_dynamic_obstacle(MpcParams{}, list, 5, mav) == nullptr);  // off
  PredictedObstacleList only_static;
  only_static.push_back(obstacle_at(Vec3(3.0, 0.0, 0.9), false));
  CHECK(nearest_dynamic_obstacle(params, only_static, 5, mav) == nullptr);
}
