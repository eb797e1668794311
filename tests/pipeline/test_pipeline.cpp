// Pipeline (issue 6, step 7): detector -> tracker -> MPC behind on_depth / on_control.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>

#include "dodge/pipeline/pipeline.hpp"
#include "dodge/plan/discretization.hpp"
#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"
#include "plan/plan_test_support.hpp"
#include "synthetic_scene.hpp"

using namespace dodge;

namespace {
using test::command_within_bounds;

// Frames at 60 Hz and an MPC step every 60 ms (every 3.6 frames: on the first frame at or after
// each control time), the model at 1 kHz as the plant, one person standing 4 m ahead.
struct Flight {
  std::unique_ptr<Pipeline> pipeline = std::make_unique<Pipeline>();
  test::SyntheticCamera camera{pipeline->params().camera.intrinsics(), pipeline->params().camera.width,
                               pipeline->params().camera.height};
  std::vector<test::BoxPerson> people{{Vec3(4.0, 0.3, 0.85)}};
  StateVector x = StateVector::Zero();
  Goal goal;
  double t = 0.0, next_control = 0.0;
  long frame = 0;
  int controls = 0, max_obstacles = 0, mpc_failures = 0;
  // The QP's first input before the MPC's output clamp, over the bounds (plan_test_support.hpp).
  double max_unclamped_input_excess = -INFINITY;
  // Against the person's truth (people[0]), over the control steps: how many handed the MPC
  // an obstacle matched in that frame (seen, not coasting), the worst distance from such an
  // obstacle's centre to the box centre, the plan's smallest distance to the person's true
  // ellipsoid (eq. 9, without the MAV radius) over its stages, and the flown MAV's at every frame.
  int controls_seen = 0;
  double max_seen_centre_error_m = 0.0;
  double min_plan_separation_m = INFINITY, min_flown_separation_m = INFINITY;
  double camera_rate_hz = 60.0;
  explicit Flight(double rate_hz = 60.0) : camera_rate_hz(rate_hz) {
    // A large room: its far wall at 9 m, beyond the detector's range, proves the space ahead
    // free (the MPC flies only where the camera has seen free space, FreeSpace).
    camera.set_background_mm(9000);
    x[kPz] = 1.5;
    goal.p_w = Vec3(8.0, 0.0, 1.5);
  }
  // Renders before the counted block is impossible (the camera's buffer is reused, no
  // allocation): render() writes into a preallocated vector.
  void frame_step(InputVector* u) {
    t = frame / camera_rate_hz;
    const DepthImageView img = camera.render(x, people, t);
    pipeline->on_depth(img, test::SyntheticCamera::pose(x, t));
    if (t + 1e-9 >= next_control) {
      MavState s;
      s.t_s = t;
      s.x = x;
      const InputVector lin_u0 = test::next_linearization_u0(pipeline->mpc());
      pipeline->on_control(t, s, goal, u);
      ++controls;
      if (pipeline->mpc_info().fallback) ++mpc_failures;
      max_unclamped_input_excess = std::max(
          max_unclamped_input_excess, test::unclamped_input_excess(pipeline->mpc(), lin_u0));
      max_obstacles = std::max(max_obstacles, pipeline->info().num_obstacles);
      score_against_truth();
      next_control += pipeline->params().mpc.dt_s;
    }
    x = plan::rk4_step(x, *u, 1.0 / camera_rate_hz, 16, pipeline->params().mpc.model);
    min_flown_separation_m =
        std::min(min_flown_separation_m, test::distance_to_ellipsoid_surface(
                                             x.segment<3>(kPx), people[0].centre_w,
                                             person_semi_axes(), 0.0));
    ++frame;
  }
  Vec3 person_semi_axes() const { return 0.5 * std::sqrt(3.0) * people[0].size; }
  void score_against_truth() {
    double error = INFINITY;
    for (const PredictedObstacle& o : pipeline->obstacles())
      if (!o.coasting) error = std::min(error, (o.p_w[0] - people[0].centre_w).norm());
    if (error < INFINITY) {
      ++controls_seen;
      max_seen_centre_error_m = std::max(max_seen_centre_error_m, error);
    }
    const plan::MpcPlan& plan = pipeline->plan();
    for (int k = 1; k <= plan.num_stages; ++k)
      min_plan_separation_m = std::min(
          min_plan_separation_m,
          test::distance_to_ellipsoid_surface(plan.x[k].segment<3>(kPx), people[0].centre_w,
                                              person_semi_axes(), 0.0));
  }
};
}  // namespace

TEST_CASE("pipeline: a person ahead is detected, tracked and fed to the MPC", "[pipeline]") {
  Flight f;
  REQUIRE(f.pipeline->init_status() == Status::Ok);
  InputVector u = InputVector::Zero();
  for (int i = 0; i < 240; ++i) f.frame_step(&u);
  INFO("controls " << f.controls << " (obstacle seen in " << f.controls_seen
                    << "), max obstacles " << f.max_obstacles << ", centre error up to "
                    << f.max_seen_centre_error_m << " m, plan separation "
                    << f.min_plan_separation_m << " m, flown " << f.min_flown_separation_m
                    << " m, final " << f.x.segment<3>(kPx).transpose());
  REQUIRE(f.pipeline->info().frames == 240);
  REQUIRE(f.controls == 67);
  // The person is in view for the first ~1.7 s (then beside the MAV as it passes): >= 20 of
  // the 60 ms control steps get the track matched in that frame.
  REQUIRE(f.controls_seen >= 20);
  // The camera sees the box's front face only: the centre behind it is up to half the 0.4 m
  // depth off along the ray, plus the depth noise; 0.25 m bounds that (0.21 m in this flight).
  REQUIRE(f.max_seen_centre_error_m <= 0.25);
  // Every plan keeps the MAV's body (radius r) out of the person, and so does the flight: the
  // chance rows (eq. 15) hold each stage outside the ellipsoid inflated by r around the estimate.
  const double r = f.pipeline->params().mpc.mav_radius_m;
  REQUIRE(f.min_plan_separation_m >= r);
  REQUIRE(f.min_flown_separation_m >= r);
  REQUIRE((f.x.segment<3>(kPx) - f.goal.p_w).norm() < 0.5);  // and it gets past, to the goal
  REQUIRE(f.mpc_failures == 0);
  // The FOV half-angles come from the intrinsics (D435: about 87 x 58 deg).
  REQUIRE(rad_to_deg(f.pipeline->params().mpc.fov.half_angle_horizontal_rad) ==
          Approx(43.5).margin(0.2));
  REQUIRE(rad_to_deg(f.pipeline->params().mpc.fov.half_angle_vertical_rad) ==
          Approx(29.0).margin(0.2));
}

TEST_CASE("pipeline: bad inputs are refused with a safe bounded command", "[pipeline]") {
  auto p = std::make_unique<Pipeline>();
  const BebopLimits& lim = p->params().mpc.limits;
  MavState s;
  s.x[kPz] = 1.5;
  s.x[kVx] = 1.0;
  Goal g;
  g.p_w = Vec3(8.0, 0.0, 1.5);
  InputVector u;
  SECTION("control before any depth frame: NotReady, braking") {
    REQUIRE(p->on_control(0.0, s, g, &u) == Status::NotReady);
    REQUIRE(command_within_bounds(u, lim));
    REQUIRE(u[kThetaCmd] < 0.0);
  }
  test::SyntheticCamera cam(p->params().camera.intrinsics(), p->params().camera.width,
                            p->params().camera.height);
  const DepthImageView img = cam.render(s.x, {}, 0.0);
  SECTION("bad frames and poses change nothing") {
    DepthImageView bad = img;
    bad.data = nullptr;
    REQUIRE(p->on_depth(bad, test::SyntheticCamera::pose(s.x, 0.0)) == Status::InvalidInput);
    bad = img;
    bad.width = 424;
    bad.stride = 848;
    REQUIRE(p->on_depth(bad, test::SyntheticCamera::pose(s.x, 0.0)) == Status::InvalidInput);
    PoseEstimate pose = test::SyntheticCamera::pose(s.x, 0.0);
    pose.q_wb.coeffs() *= 2.0;
    REQUIRE(p->on_depth(img, pose) == Status::InvalidInput);
    pose = test::SyntheticCamera::pose(s.x, 0.0);
    pose.sigma_p_w(1, 1) = -1.0;
    REQUIRE(p->on_depth(img, pose) == Status::InvalidInput);
    REQUIRE(p->info().frames == 0);
  }
  SECTION("after a frame: NaN state, NaN time, NaN goal") {
    REQUIRE(p->on_depth(img, test::SyntheticCamera::pose(s.x, 0.0)) == Status::Ok);
    MavState bad = s;
    bad.x[kVz] = std::numeric_limits<double>::quiet_NaN();
    REQUIRE(p->on_control(0.0, bad, g, &u) == Status::InvalidInput);
    REQUIRE(command_within_bounds(u, lim));
    REQUIRE(p->on_control(std::numeric_limits<double>::quiet_NaN(), s, g, &u) ==
            Status::InvalidInput);
    REQUIRE(command_within_bounds(u, lim));
    Goal bad_goal = g;
    bad_goal.p_w.x() = std::numeric_limits<double>::infinity();
    REQUIRE(p->on_control(0.0, s, bad_goal, &u) == Status::InvalidInput);
    REQUIRE(command_within_bounds(u, lim));
    REQUIRE(p->on_control(0.0, s, g, &u) == Status::Ok);
  }
  SECTION("invalid parameters") {
    PipelineParams params;
    params.camera.fx = -1.0;
    auto bad = std::make_unique<Pipeline>(params);
    REQUIRE(bad->init_status() == Status::InvalidInput);
    REQUIRE(bad->on_control(0.0, s, g, &u) == Status::InvalidInput);
    REQUIRE(command_within_bounds(u, lim));
  }
}

static void run_without_allocations(int frames, double camera_rate_hz) {
  Flight f(camera_rate_hz);
  InputVector u = InputVector::Zero();
  for (int i = 0; i < 30; ++i) f.frame_step(&u);  // first frames, tracks born
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < frames; ++i) f.frame_step(&u);
  });
  REQUIRE(std::isfinite(f.max_unclamped_input_excess));
  REQUIRE(f.max_unclamped_input_excess <= test::kInputBoundTolerance);
}

TEST_CASE("pipeline: no allocation over 600 frames and 167 control steps", "[pipeline]") {
  run_without_allocations(600, 60.0);
}

TEST_CASE("pipeline: no allocation over 10 000 control steps", "[pipeline][slow]") {
  // One frame per control step (16.7 Hz camera) keeps the test to the MPC's pace.
  run_without_allocations(10000, 1.0 / 0.06);
}

TEST_CASE("pipeline: identical inputs give bit-identical detections, tracks and commands",
          "[pipeline]") {
  REQUIRE_DETERMINISTIC([](test::ByteRecorder& rec) {
    Flight f;
    InputVector u = InputVector::Zero();
    for (int i = 0; i < 150; ++i) {
      f.frame_step(&u);
      rec.add(u);
      rec.add(f.pipeline->info().num_obstacles);
      for (const PredictedObstacle& o : f.pipeline->obstacles()) rec.add(o.p_w[5]);
      for (int k = 0; k <= f.pipeline->plan().num_stages; ++k) rec.add(f.pipeline->plan().x[k]);
    }
  });
}

TEST_CASE("pipeline: a wall ahead fills the static map and reaches on_control as static boxes",
          "[pipeline]") {
  auto run = [](bool map_enabled) {
    PipelineParams params;
    params.free_space.constrain_mpc = true;  // the frontier's boxes too
    params.map.enabled = map_enabled;
    auto pipeline = std::make_unique<Pipeline>(params);
    REQUIRE(pipeline->init_status() == Status::Ok);
    test::SyntheticCamera camera(params.camera.intrinsics(), params.camera.width, params.camera.height);
    // A wall 3 m ahead, 4 m wide and 2.8 m high: a structure, not a track.
    const std::vector<test::BoxPerson> wall{{Vec3(3.1, 0.0, 1.4), Vec3(0.2, 4.0, 2.8)}};
    StateVector x = StateVector::Zero();
    x[kPz] = 1.5;
    for (int f = 0; f < 6; ++f) {
      const double t = f / 60.0;
      REQUIRE(pipeline->on_depth(camera.render(x, wall, t), test::SyntheticCamera::pose(x, t)) ==
              Status::Ok);
    }
    MavState s;
    s.t_s = 0.1;
    s.x = x;
    Goal goal;
    goal.p_w = Vec3(8.0, 0.0, 1.5);
    InputVector u;
    pipeline->on_control(0.1, s, goal, &u);
    CHECK(pipeline->tracks().empty());
    if (!map_enabled) {
      CHECK(pipeline->info().num_static_cells == 0);
      CHECK(pipeline->info().num_static_boxes == 0);
      CHECK(pipeline->static_boxes().empty());
      return;
    }
    CHECK(pipeline->info().map_status == Status::Ok);
    CHECK(pipeline->info().num_static_cells == pipeline->static_map().info().num_reported);
    // 4 m of wall face in 0.15 m cells, each within the query radius (4 m) of the MAV.
    CHECK(pipeline->info().num_static_cells >= 20);
    CHECK(pipeline->info().num_static_boxes == pipeline->static_boxes().size());
    // The map's boxes on the wall, then the known-free space's frontier round the MAV (the
    // image has no data beside the wall: only the MAV's own disc and the space in front of
    // the wall are known free).
    const int frontier = pipeline->info().num_frontier_boxes;
    CHECK(frontier > 0);
    CHECK(pipeline->info().num_static_boxes - frontier >= 20);
    for (const StaticBox& b : pipeline->static_boxes()) {
      if (b.id >= kFrontierBoxIdBase) {
        const Vec3 c = 0.5 * (b.min_w + b.max_w);
        CHECK_FALSE(pipeline->free_space().seen_free(c.x(), c.y()));
        continue;
      }
      CHECK(b.min_w.x() >= 2.7);
      CHECK(b.max_w.x() <= 3.5);
      CHECK(b.max_w.z() > 2.0);
    }
  };
  SECTION("map enabled") { run(true); }
  SECTION("map disabled") { run(false); }
}
