// Summary metrics on hand-made trajectories: the numbers summary.json reports are the ones a
// hand calculation gives.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "dodge/harness/run_metrics.hpp"
#include "dodge/harness/summary.hpp"
#include "support/temp_dir.hpp"

using namespace dodge;
using namespace dodge::harness;
using dodge::world::Scenario;
using dodge::world::World;

namespace {

// One person standing still at (5, 0) (semi-axes 0.4, 0.4, 0.9, centre at 0.9 m height), a
// pillar of radius 0.2 at (5, 3); the MAV flies along y = y_offset at 1.2 m height.
Scenario standing_person() {
  Scenario s;
  s.name = "hand_made";
  s.duration_s = 20;
  s.bounds_min = Vec3(-1, -4, 0);
  s.bounds_max = Vec3(11, 4, 3);
  s.mav.start = Vec3(0, 0, 1.2);
  s.mav.goal = Vec3(10, 0, 1.2);
  s.mav.goal_tolerance_m = 1.6;  // reached from the offset straight flights below
  world::WalkerSpec w;
  w.waypoints = {Vec3(5, 0, 0.9)};
  s.walkers.push_back(w);
  world::StaticObstacleSpec pillar;
  pillar.kind = world::StaticKind::Cylinder;
  pillar.center = Vec3(5, 3, 1.5);
  pillar.radius_m = 0.2;
  pillar.height_m = 3.0;
  s.static_obstacles.push_back(pillar);
  return s;
}

// A straight flight at 1 m/s along x at lateral offset y, logged at 1 kHz for `seconds`.
RunResult fly_straight(const World& world, double y, double seconds, std::uint64_t seed) {
  RunResult r;
  r.seed = seed;
  RunMonitor m(world, r);
  for (int k = 0; k <= static_cast<int>(seconds * 1000); ++k) {
    const double t = k * 1e-3;
    const Vec3 p(t, y, 1.2);
    m.on_plant_step(t, p, Vec3(1, 0, 0));
    if (m.check_goal(t, p)) break;
  }
  r.end_time_s = r.goal_reached ? r.time_to_goal_s : seconds;
  r.end_reason = r.goal_reached ? "goal" : "timeout";
  return r;
}

}  // namespace

TEST_CASE("separation is the distance from the MAV centre to the ellipsoid surface",
          "[summary]") {
  const World world(standing_person());
  // Passing 1.0 m beside the person's axis at 1.2 m height: the nearest surface point of the
  // (0.4, 0.4, 0.9) ellipsoid centred at 0.9 m is found exactly.
  const RunResult r = fly_straight(world, 1.0, 12.0, 1);
  CHECK(r.goal_reached);
  CHECK(r.time_to_goal_s == Approx(10.0 - std::sqrt(1.6 * 1.6 - 1.0)).margin(1e-3));
  CHECK(r.min_separation_time_s == Approx(5.0).margin(1e-3));
  CHECK(r.min_separation_m == Approx(world::World::separation(
                                  world.obstacles_at(5.0)[1], Vec3(5, 1, 1.2))).margin(1e-9));
  CHECK(r.min_separation_m > 0.6);   // a sphere of radius 0.4 would say exactly 0.6 ...
  CHECK(r.min_separation_m < 0.62);  // ... the ellipsoid is slightly farther at 0.3 m above its centre
  CHECK_FALSE(r.collision);
  CHECK(r.max_speed_mps == Approx(1.0));
}

TEST_CASE("a pass closer than the MAV radius is a collision, even between control steps",
          "[summary]") {
  const World world(standing_person());
  const RunResult r = fly_straight(world, 0.75, 12.0, 2);
  CHECK(r.collision);
  CHECK(r.min_separation_m < 0.4);
  CHECK(r.min_separation_m > 0.3);
}

TEST_CASE("time over the speed limit counts the horizontal speed above 1.05 x the limit",
          "[summary]") {
  Scenario scenario = standing_person();
  scenario.mav.max_speed_mps = 1.0;
  const World world(scenario);
  std::vector<RunResult> runs(2);
  RunMonitor a(world, runs[0]), b(world, runs[1]);
  const Vec3 p(0, -3, 1.2);  // far from the person and the pillar
  for (int k = 0; k < 500; ++k) a.on_plant_step(k * 1e-3, p, Vec3(1.0, 0, 0));   // at the limit
  for (int k = 0; k < 250; ++k) a.on_plant_step(k * 1e-3, p, Vec3(0, 1.06, 0));  // over
  // 1.0 horizontally: a climb or a descent does not count against the horizontal limit.
  for (int k = 0; k < 250; ++k) b.on_plant_step(k * 1e-3, p, Vec3(0.6, 0.8, 3.0));
  CHECK(runs[0].plant_steps == 750);
  CHECK(runs[0].over_speed_limit_steps == 250);
  CHECK(runs[1].over_speed_limit_steps == 0);
  runs[0].relaxed_state_row_steps = 3;
  runs[1].relaxed_state_row_steps = 2;
  runs[1].free_response_relaxation_steps = 1;
  const Summary s = summarise("speed", runs);
  CHECK(s.over_speed_limit_fraction == Approx(0.25));
  CHECK(s.relaxed_state_row_steps == 5);
  CHECK(s.free_response_relaxation_steps == 1);
  dodge::test::TempDir dir;
  write_summary_json(dir.file("summary.json"), s);
  std::ifstream in(dir.file("summary.json"));
  std::stringstream text;
  text << in.rdbuf();
  CHECK_THAT(text.str(), Catch::Contains("\"over_speed_limit_fraction\": 0.25") &&
                             Catch::Contains("\"relaxed_state_row_steps\": 5") &&
                             Catch::Contains("\"free_response_relaxation_steps\": 1"));
  CHECK_THAT(format_summary_table(s), Catch::Contains("25.00 % of the time over 1.05 x the limit"));
}

TEST_CASE("summary aggregates collisions, goals, separation and tracking error", "[summary]") {
  const World world(standing_person());
  std::vector<RunResult> runs = {fly_straight(world, 1.0, 12.0, 10), fly_straight(world, 0.75, 12.0, 11),
                                 fly_straight(world, -1.5, 5.0, 12)};
  // Tracks of the first run: errors 0.3 m / 0.4 m/s and 0.4 m / 0 m/s -> RMSE sqrt(0.125), sqrt(0.08).
  RunMonitor m(world, runs[0]);
  m.on_tracks(1.0, {TrackSample{1, true, Vec3(5.3, 0, 0.9), Vec3(0, 0.4, 0)}});
  m.on_tracks(2.0, {TrackSample{1, true, Vec3(5, 0.4, 0.9), Vec3(0, 0, 0)},
                    TrackSample{2, false, Vec3(8, 0, 1), Vec3::Zero()},    // tentative: ignored
                    TrackSample{3, true, Vec3(8, -2, 1), Vec3::Zero()},    // nothing there: false
                    TrackSample{4, true, Vec3(5, 2.9, 1.5), Vec3::Zero()}, // the pillar: true, no error
                    TrackSample{5, true, Vec3(10.8, 0, 1), Vec3::Zero()}}); // at the wall: not false
  // A track coasting on prediction (not updated in its frame): scored apart, 0.2 m / 0.6 m/s.
  m.on_tracks(3.0, {TrackSample{6, true, Vec3(5, -0.2, 0.9), Vec3(0.6, 0, 0), false}});
  runs[0].detect_us = {1000, 2000, 3000, 4000, 5000};
  runs[0].mpc_us = {10000, 20000};
  runs[0].mpc_status = {{"ok", 2}};
  runs[1].mpc_status = {{"fallback", 1}};

  const Summary s = summarise("hand_made", runs);
  CHECK(s.runs == 3);
  CHECK(s.collisions == 1);
  CHECK(s.goal_reached == 2);
  const double t0 = 10.0 - std::sqrt(1.6 * 1.6 - 1.0), t1 = 10.0 - std::sqrt(1.6 * 1.6 - 0.75 * 0.75);
  CHECK(s.mean_time_to_goal_s == Approx((t0 + t1) / 2).margin(1e-3));
  CHECK(s.min_separation_m == runs[1].min_separation_m);
  CHECK(s.max_speed_mps == Approx(1.0));
  CHECK(s.track_pos_rmse_m == Approx(std::sqrt((0.09 + 0.16) / 2)));
  CHECK(s.track_vel_rmse_mps == Approx(std::sqrt(0.16 / 2)));
  CHECK(s.track_samples == 2);
  CHECK(s.coast_pos_rmse_m == Approx(0.2));
  CHECK(s.coast_vel_rmse_mps == Approx(0.6));
  CHECK(s.coast_samples == 1);
  // One false track over the three flights' time.
  CHECK(s.false_tracks_per_min == Approx(1.0 / ((t0 + t1 + 5.0) / 60.0)).epsilon(1e-3));
  CHECK(s.detect_ms.p50 == Approx(3.0));
  CHECK(s.detect_ms.p75 == Approx(4.0));
  CHECK(s.detect_ms.max == Approx(5.0));
  CHECK(s.mpc_ms.p99 == Approx(19.9));
  CHECK(s.mpc_status.at("ok") == 2);
  CHECK(s.mpc_status.at("fallback") == 1);
  CHECK(s.mpc_status.at("infeasible") == 0);
  REQUIRE(s.failed_runs.size() == 2);
  CHECK_THAT(s.failed_runs[0], Catch::StartsWith("11: collision"));
  CHECK_THAT(s.failed_runs[1], Catch::StartsWith("12: timeout"));
  // p5 of the pooled nearest-obstacle samples (100 Hz) lies between the runs' minima and the rest.
  CHECK(s.separation_p5_m >= s.min_separation_m);
  CHECK(s.separation_p5_m < 1.5);

  SECTION("summary.json carries every key, with null for unknown values") {
    dodge::test::TempDir dir;
    write_summary_json(dir.file("summary.json"), s);
    std::ifstream in(dir.file("summary.json"));
    std::stringstream text;
    text << in.rdbuf();
    for (const char* key : {"\"scenario\": \"hand_made\"", "\"runs\": 3", "\"collisions\": 1",
                            "\"goal_reached\": 2", "\"min_separation_m\"", "\"separation_p5_m\"",
                            "\"mean_time_to_goal_s\"", "\"max_speed_mps\"", "\"track_pos_rmse_m\"",
                            "\"track_vel_rmse_mps\"", "\"coast_pos_rmse_m\"", "\"coast_vel_rmse_mps\"", "\"false_tracks_per_min\"", "\"detect_ms\": {\"p50\": 3,",
                            "\"mpc_ms\"", "\"mpc_status\": {", "\"fallback\": 1"})
      CHECK_THAT(text.str(), Catch::Contains(key));
    const Summary empty = summarise("none", {});
    write_summary_json(dir.file("empty.json"), empty);
    std::ifstream in2(dir.file("empty.json"));
    std::stringstream text2;
    text2 << in2.rdbuf();
    CHECK_THAT(text2.str(), Catch::Contains("\"track_pos_rmse_m\": null"));
  }
  SECTION("the printed table names every number with its unit") {
    const std::string table = format_summary_table(s);
    CHECK_THAT(table, Catch::Contains("collisions") && Catch::Contains("1 runs"));
    CHECK_THAT(table, Catch::Contains("goal reached") && Catch::Contains("66.7 %"));
    CHECK_THAT(table, Catch::Contains("track position RMSE") && Catch::Contains(" m\n"));
  }
}

TEST_CASE("percentiles interpolate like numpy", "[summary]") {
  CHECK(percentile({}, 0.5) == 0.0);
  CHECK(percentile({7}, 0.99) == 7.0);
  CHECK(percentile({4, 1, 3, 2}, 0.5) == Approx(2.5));
  CHECK(percentile({1, 2, 3, 4, 5}, 0.05) == Approx(1.2));
}

TEST_CASE("the MPC's static-map use adds up over steps and runs", "[summary]") {
  const auto step = [](double slack, int boxes, int faces, double margin) {
    plan::MpcInfo info;
    info.static_slack = slack;
    info.num_static_boxes = boxes;
    info.num_static_faces = faces;
    info.min_static_margin = faces > 0 ? margin : std::numeric_limits<double>::infinity();
    return info;
  };
  RunResult a, b;
  a.static_usage.add(step(0.0, 4, 10, 0.30));
  a.static_usage.add(step(5e-7, 2, 6, 0.10));   // below the 1e-6 m threshold: not counted
  a.static_usage.add(step(0.02, 6, 14, -0.02));
  b.static_usage.add(step(0.0, 0, 0, 0.0));     // no faces: its +inf margin is not the minimum
  b.static_usage.add(step(0.05, 8, 20, 0.05));
  CHECK(a.static_usage.slack_steps == 1);
  CHECK(a.static_usage.min_margin_m == -0.02);
  CHECK(b.static_usage.min_margin_m == 0.05);
  a.end_reason = b.end_reason = "timeout";
  const Summary s = summarise("hand_made", {a, b});
  CHECK(s.static_usage.steps == 5);
  CHECK(s.static_usage.slack_steps == 2);
  CHECK(s.static_usage.max_slack_m == 0.05);
  CHECK(s.static_usage.mean_boxes() == Approx(20.0 / 5));
  CHECK(s.static_usage.mean_faces() == Approx(50.0 / 5));
  CHECK(s.static_usage.min_margin_m == -0.02);
  CHECK_THAT(format_summary_table(s), Catch::Contains("static boxes / faces per step   4.0 / 10.0 (mean over 5 steps)"));
  CHECK_THAT(format_summary_table(s), Catch::Contains("static slack                    max 0.0500 m, 2 steps > 1e-6 m; min margin -0.020 m"));
  dodge::test::TempDir dir;
  write_summary_json(dir.file("summary.json"), s);
  std::ifstream in(dir.file("summary.json"));
  std::stringstream text;
  text << in.rdbuf();
  CHECK_THAT(text.str(), Catch::Contains("\"static\": {\"steps\": 5, \"max_slack_m\": 0.05, \"slack_steps\": 2, "
                                         "\"mean_boxes\": 4, \"mean_faces\": 10, \"min_margin_m\": -0.02}"));
  // Without faces in any step there is no margin to report.
  RunResult c;
  c.end_reason = "timeout";
  c.static_usage.add(step(0.0, 0, 0, 0.0));
  CHECK_THAT(format_summary_table(summarise("empty", {c})), Catch::Contains("min margin n/a"));
}
