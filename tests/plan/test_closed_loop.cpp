// Closed loop with the model as the plant and true obstacle states (issue 6, step 6).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "closed_loop.hpp"
#include "dodge/math/angles.hpp"

using namespace dodge;
using namespace dodge::plan;
using dodge::test::Walker;

namespace {
StateVector start_state() {
  StateVector x = StateVector::Zero();
  x[kPz] = 1.5;
  return x;
}
Goal goal_ahead() {
  Goal g;
  g.p_w = Vec3(8.0, 0.0, 1.5);
  return g;
}
void require_clean(const test::ClosedLoopResult& r) {
  std::printf("[closed loop] min separation %.4f m at %.3f s, max FOV slack %.4f m, max obstacle "
              "slack %.4f, max QP iterations %d, fallbacks %d, final (%.3f %.3f %.3f)\n",
              r.min_separation_m, r.min_separation_t_s, r.max_fov_slack, r.max_obstacle_slack,
              r.max_qp_iterations, r.fallbacks, r.final_position.x(), r.final_position.y(),
              r.final_position.z());
  INFO("fallbacks " << r.fallbacks << ", max QP iterations " << r.max_qp_iterations
                    << ", max FOV slack " << r.max_fov_slack << ", max obstacle slack "
                    << r.max_obstacle_slack << ", unclamped input excess "
                    << r.max_unclamped_input_excess);
  CHECK(std::isfinite(r.max_unclamped_input_excess));  // measured: one SQP iteration, steps solved
  CHECK(r.max_unclamped_input_excess <= test::kInputBoundTolerance);
  CHECK(r.fallbacks == 0);
  CHECK(r.fov_violations_beyond_slack == 0);
}
}  // namespace

TEST_CASE("closed loop: a goal 8 m ahead is reached and held within 0.2 m", "[plan][closed_loop]") {
  const MpcParams params;
  const auto r = test::run_closed_loop(params, start_state(), goal_ahead(), {});
  require_clean(r);
  double worst = 0.0, first_reach = -1.0;
  for (std::size_t i = 0; i < r.positions.size(); ++i) {
    const double e = (r.positions[i] - goal_ahead().p_w).norm();
    if (first_reach < 0.0 && e <= 0.2) first_reach = r.times[i];
    if (r.times[i] >= 10.0) worst = std::max(worst, e);
  }
  for (std::size_t i = 0; i < r.positions.size(); i += 8)
    if (r.times[i] < 4.0) std::printf("[closed loop] t %.2f x %.3f\n", r.times[i], r.positions[i].x());
  INFO("reached at " << first_reach << " s; worst error after 10 s " << worst);
  REQUIRE(first_reach > 0.0);
  REQUIRE(first_reach < 10.0);
  REQUIRE(worst <= 0.2);
}

// A long cruise at the speed limit with gusts and a noisy velocity estimate: x0 is over the
// limit about half the time. The state rows x0 makes infeasible are widened only as far as a
// braking flight exceeds them (condensing.hpp); widened to the free response instead, each
// plan rode its widened bound, the next step widened further, and the speed ratcheted to
// ~15-35 % over the limit (issue 7: the simulator's flights at up to 2.4 m/s with a 1.5 m/s
// limit).
TEST_CASE("closed loop: gusts and velocity-estimate noise do not ratchet the speed past its limit",
          "[plan][closed_loop][slow]") {  // 24 s of 1 kHz plant: host Release only (~10 s in qemu)
  MpcParams params;
  params.limits.max_vxy_mps = 1.5;
  test::ClosedLoopOptions options;
  options.duration_s = 12.0;
  options.gust_sigma_mps2 = 0.3;
  options.velocity_noise_mps = 0.05;
  Goal far_goal;
  far_goal.p_w = Vec3(40.0, 0.0, 1.5);  // never reached: the whole run cruises
  for (const std::uint64_t seed : {1u, 2u}) {
    options.seed = seed;
    const auto r = test::run_closed_loop(params, start_state(), far_goal, {}, options);
    INFO("seed " << seed << ": max speed " << r.max_horizontal_speed_mps << " m/s, "
                 << r.relaxed_to_free_response << " steps relaxed to the free response, "
                 << "unclamped input excess " << r.max_unclamped_input_excess);
    CHECK(r.fallbacks == 0);
    CHECK(r.max_unclamped_input_excess <= test::kInputBoundTolerance);
    CHECK(r.max_horizontal_speed_mps <= 1.5 * 1.06);
  }
}

TEST_CASE("closed loop: a static obstacle on the straight line is avoided by >= 0.4 m at 1 kHz",
          "[plan][closed_loop]") {
  const MpcParams params;
  Walker w;
  w.p0 = Vec3(4.0, 0.0, 0.85);
  const auto r = test::run_closed_loop(params, start_state(), goal_ahead(), {w});
  require_clean(r);
  INFO("min separation " << r.min_separation_m << " m at " << r.min_separation_t_s << " s; final "
                         << r.final_position.transpose());
  REQUIRE(r.min_separation_m >= 0.4);
  REQUIRE((r.final_position - goal_ahead().p_w).norm() < 0.3);
}

TEST_CASE("closed loop: a walker crossing at 1.2 m/s is avoided", "[plan][closed_loop]") {
  const MpcParams params;
  Walker w;
  // Timed to reach the straight line where the MAV would be (x = 4 m at about 2.5 s).
  w.p0 = Vec3(4.0, -3.0, 0.85);
  w.v = Vec3(0.0, 1.2, 0.0);
  const auto r = test::run_closed_loop(params, start_state(), goal_ahead(), {w});
  require_clean(r);
  INFO("min separation " << r.min_separation_m << " m at " << r.min_separation_t_s << " s");
  REQUIRE(r.min_separation_m >= 0.4);
}

TEST_CASE("closed loop: a walker head-on is avoided", "[plan][closed_loop]") {
  const MpcParams params;
  Walker w;
  w.p0 = Vec3(9.0, 0.1, 0.85);
  w.v = Vec3(-1.2, 0.0, 0.0);
  const auto r = test::run_closed_loop(params, start_state(), goal_ahead(), {w});
  require_clean(r);
  INFO("min separation " << r.min_separation_m << " m at " << r.min_separation_t_s << " s");
  REQUIRE(r.min_separation_m >= 0.4);
}

// Lab seeds 58 and 67 (issue 7): the MAV came in high, passed above the goal at 1.8 m, and the
// plan's small reverse velocity turned the yaw reference 180 deg; spinning beside the end wall,
// its FOV rows (eq. 16) turned away from the goal, it drifted out of the room. The same state as
// seed 58 at 6.4 s (0.1 m past the goal, 0.6 m above it, 0.5 m from the wall row), no sensing.
TEST_CASE("closed loop: just past a goal and above it, the MAV settles without turning around",
          "[plan][closed_loop]") {
  MpcParams params;
  params.workspace.min_w = Vec3(-0.6, -3.6, 0.3);  // the lab, shrunk by the MAV's radius
  params.workspace.max_w = Vec3(8.6, 3.6, 2.6);
  StateVector x0 = StateVector::Zero();
  x0.segment<3>(kPx) = Vec3(8.095, 0.127, 1.830);
  x0.segment<3>(kVx) = Vec3(0.374, 0.026, -0.286);
  x0[kPhi] = 0.015;
  x0[kTheta] = -0.090;
  x0[kPsi] = -0.181;
  Goal goal;
  goal.p_w = Vec3(8.0, 0.0, 1.2);
  test::ClosedLoopOptions options;
  options.duration_s = 6.0;
  const auto r = test::run_closed_loop(params, x0, goal, {}, options);
  require_clean(r);
  double max_x = -1e9, first_reach = -1.0, max_turn = 0.0;
  for (std::size_t i = 0; i < r.positions.size(); ++i) {
    max_x = std::max(max_x, r.positions[i].x());
    if (first_reach < 0.0 && (r.positions[i] - goal.p_w).norm() <= 0.3) first_reach = r.times[i];
    max_turn = std::max(max_turn, std::fabs(angle_difference(r.yaws[i], x0[kPsi])));
  }
  INFO("reached at " << first_reach << " s, max x " << max_x << " m, max turn " << max_turn
                     << " rad, final " << r.final_position.transpose());
  CHECK(max_turn < 0.5);  // 2.5 rad (a half turn and back) when psi_bar follows the velocity
  CHECK(max_x <= 8.6);
  REQUIRE(first_reach > 0.0);
  REQUIRE((r.final_position - goal.p_w).norm() < 0.3);
}
