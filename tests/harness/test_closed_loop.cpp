// The closed loop end to end on a short, small-image scenario: deterministic per seed, logs
// complete, and its --save-frames output replays (dodge-replay) to the same detections.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "dodge/harness/closed_loop.hpp"
#include "dodge/params/pipeline_params_yaml.hpp"
#include "dodge/params/yaml_reader.hpp"
#include "dodge/port/csv_reader.hpp"
#include "support/temp_dir.hpp"

using namespace dodge;
using namespace dodge::harness;
namespace fs = std::filesystem;

namespace {

// A person crossing 2.5 m ahead; a 424x240 camera (f = 215, the same 87 deg field of view) to
// keep the test fast; 1.5 s of flight.
world::Scenario short_crossing() {
  world::Scenario s;
  s.name = "short_crossing";
  s.duration_s = 1.5;
  s.bounds_min = Vec3(-1, -3, 0);
  s.bounds_max = Vec3(8, 3, 3);
  s.mav.start = Vec3(0, 0, 1.2);
  s.mav.goal = Vec3(7, 0, 1.2);
  world::WalkerSpec w;
  w.waypoints = {Vec3(2.5, -2, 0.9), Vec3(2.5, 2, 0.9)};
  s.walkers.push_back(w);
  s.sensor.width = 424;
  s.sensor.height = 240;
  s.sensor.fx = s.sensor.fy = 215;
  s.sensor.cx = 211.5;
  s.sensor.cy = 119.5;
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunResult run(const world::Scenario& s, std::uint64_t seed, const std::string& dir, bool frames) {
  RunOptions o;
  o.out_dir = dir;
  o.save_frames = frames;
  return run_closed_loop(s, pipeline_params_for(s, PipelineParams{}), seed, o);
}

}  // namespace

TEST_CASE("a closed-loop run writes complete logs and is deterministic per seed", "[closed_loop]") {
  dodge::test::TempDir dir;
  const world::Scenario s = short_crossing();
  const RunResult a = run(s, 7, dir.file("a"), false);
  const RunResult b = run(s, 7, dir.file("b"), false);
  const RunResult c = run(s, 8, dir.file("c"), false);
  for (const char* f : {"trajectory.csv", "obstacles_truth.csv", "detections.csv", "tracks.csv",
                        "plans.csv", "timing.csv"}) {
    INFO(f);
    CHECK(fs::exists(fs::path(dir.file("a")) / f));
    CHECK(slurp(fs::path(dir.file("a")) / f).size() > 0);
  }
  CHECK_FALSE(fs::exists(dir.file("a") + ".partial"));
  // Same seed, same run: the logged states are bit-identical (timings are not logged there).
  CHECK(slurp(fs::path(dir.file("a")) / "trajectory.csv") == slurp(fs::path(dir.file("b")) / "trajectory.csv"));
  CHECK(slurp(fs::path(dir.file("a")) / "tracks.csv") == slurp(fs::path(dir.file("b")) / "tracks.csv"));
  CHECK(slurp(fs::path(dir.file("a")) / "trajectory.csv") != slurp(fs::path(dir.file("c")) / "trajectory.csv"));
  CHECK(a.end_time_s == Approx(1.5).margin(2e-3));
  CHECK(a.end_reason == "timeout");
  // 60 Hz frames and 60 ms control steps over 1.5 s.
  CHECK(a.detect_us.size() == 90);
  CHECK(a.mpc_us.size() == 25);
  CHECK(a.min_separation_m < 10.0);
  CHECK(a.max_speed_mps > 0.3);  // it moved toward the goal
  const port::CsvTable traj = port::read_csv((fs::path(dir.file("a")) / "trajectory.csv").string());
  CHECK(traj.rows.size() == 150);
  (void)b;
  (void)c;
}

TEST_CASE("sim --save-frames output replays to the same detections", "[closed_loop]") {
  dodge::test::TempDir dir;
  const world::Scenario s = short_crossing();
  run(s, 3, dir.file("run"), true);
  const fs::path frames = fs::path(dir.file("run")) / "frames";
  REQUIRE(fs::exists(frames / "camera.yaml"));
  REQUIRE(fs::exists(frames / "depth" / "000089.png"));
  const std::string cmd = std::string(DODGE_REPLAY_EXE) + " --input '" + frames.string() +
                          "' --out '" + dir.file("replay") + "' > /dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  const std::string sim = slurp(fs::path(dir.file("run")) / "detections.csv");
  const std::string replay = slurp(fs::path(dir.file("replay")) / "detections.csv");
  CHECK(sim.size() > 200);  // the crossing person is detected
  CHECK(sim == replay);
  CHECK(slurp(fs::path(dir.file("run")) / "tracks.csv") == slurp(fs::path(dir.file("replay")) / "tracks.csv"));
}

namespace {

// short_crossing with a cabinet across the path 3.5 m ahead (2 m wide, 1 m high): the static
// map has something to show from the first frames on.
world::Scenario crossing_with_cabinet() {
  world::Scenario s = short_crossing();
  world::StaticObstacleSpec cabinet;
  cabinet.center = Vec3(3.8, 0.0, 0.5);
  cabinet.size = Vec3(0.6, 2.0, 1.0);
  s.static_obstacles.push_back(cabinet);
  return s;
}

// static_map.csv's rows grouped by frame.
std::map<long, std::vector<std::vector<double>>> snapshots_of(const port::CsvTable& t) {
  std::map<long, std::vector<std::vector<double>>> out;
  for (const std::vector<double>& r : t.rows) out[static_cast<long>(r[0])].push_back(r);
  return out;
}

}  // namespace

TEST_CASE("static_map.csv holds the map's reported cells every second and at the last frame",
          "[closed_loop]") {
  dodge::test::TempDir dir;
  const world::Scenario s = crossing_with_cabinet();
  run(s, 5, dir.file("run"), true);
  const port::CsvTable t = port::read_csv((fs::path(dir.file("run")) / "static_map.csv").string());
  REQUIRE(t.header == std::vector<std::string>{"frame", "t_s", "ix", "iy", "x_min_m", "y_min_m",
                                               "x_max_m", "y_max_m", "z_min_m", "z_max_m",
                                               "slabs", "hits", "last_seen_t_s"});
  const auto snapshots = snapshots_of(t);
  // 90 frames at 60 Hz: snapshots at frames 0 (t = 0, an empty map: no rows), 60 (t = 1 s) and
  // the last, 89.
  std::vector<long> frames;
  for (const auto& [frame, rows] : snapshots) frames.push_back(frame);
  CHECK(frames == std::vector<long>{60, 89});
  const double cell = StaticMapParams{}.cell_size_m;
  int near_cabinet = 0;
  double near_y_min = 1e9, near_y_max = -1e9;
  for (const std::vector<double>& r : t.rows) {
    INFO("row at frame " << r[0] << " cell " << r[2] << ", " << r[3]);
    // The occupied part of the cell's square (StaticMap::box_of), never outside it.
    CHECK(r[4] >= r[2] * cell - 1e-9);
    CHECK(r[5] >= r[3] * cell - 1e-9);
    CHECK(r[6] <= (r[2] + 1) * cell + 1e-9);
    CHECK(r[7] <= (r[3] + 1) * cell + 1e-9);
    CHECK(r[6] >= r[4]);
    CHECK(r[7] >= r[5]);
    CHECK(r[8] <= r[9]);
    // The slab mask: some slab occupied, within the map's 16 slabs.
    CHECK(r[10] >= 1.0);
    CHECK(r[10] < 65536.0);
    CHECK(r[11] >= StaticMapParams{}.min_hits);  // reported cells only
    CHECK(r[12] <= r[1] + 1e-12);                // seen at or before the snapshot
    // Within a cell of the cabinet's footprint x [3.5, 4.1], y [-1, 1].
    if (r[6] > 3.5 - cell && r[4] < 4.1 + cell && r[7] > -1.0 - cell && r[5] < 1.0 + cell) {
      ++near_cabinet;
      near_y_min = std::min(near_y_min, r[5]);
      near_y_max = std::max(near_y_max, r[7]);
    }
  }
  // The cabinet's face, 2 m wide, is mapped over most of its width.
  CHECK(near_cabinet >= 5);
  CHECK(near_y_max - near_y_min >= 1.0);
  // The last snapshot is the map after the last frame: as many cells as timing.csv's last
  // depth row reports (PipelineInfo::num_static_cells).
  std::istringstream timing(slurp(fs::path(dir.file("run")) / "timing.csv"));
  std::string line, last_depth;
  std::getline(timing, line);
  CHECK_THAT(line, Catch::EndsWith(",static_cells,static_boxes,static_faces,static_slack_m,"
                                   "min_static_margin_m,waypoint_x,waypoint_y,waypoint_z"));
  while (std::getline(timing, line))
    if (line.find(",depth,") != std::string::npos) last_depth = line;
  std::vector<std::string> depth_fields;
  std::stringstream depth_row(last_depth);
  for (std::string x; std::getline(depth_row, x, ',');) depth_fields.push_back(x);
  REQUIRE(depth_fields.size() >= 12);
  CHECK(std::stoul(depth_fields[11]) == snapshots.at(89).size());  // static_cells

  // The replay of the recording builds the same map; with --goal it logs the MPC's static use.
  const fs::path frames_dir = fs::path(dir.file("run")) / "frames";
  const std::string cmd = std::string(DODGE_REPLAY_EXE) + " --input '" + frames_dir.string() +
                          "' --out '" + dir.file("replay") + "' --goal 7,0,1.2 > /dev/null";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(slurp(fs::path(dir.file("replay")) / "static_map.csv") ==
        slurp(fs::path(dir.file("run")) / "static_map.csv"));
  std::istringstream controls(slurp(fs::path(dir.file("replay")) / "controls.csv"));
  std::getline(controls, line);
  CHECK(line == "t_s,frame,status,obstacles,qp_iterations,fallback,static_boxes,static_faces,"
                "static_slack_m,min_static_margin_m,waypoint_x,waypoint_y,waypoint_z");
  int steps = 0, steps_with_boxes = 0;
  while (std::getline(controls, line)) {
    ++steps;
    std::vector<std::string> f;
    std::stringstream fields(line);
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    REQUIRE(f.size() == 13);
    if (std::stoi(f[6]) > 0) ++steps_with_boxes;
  }
  CHECK(steps == 25);  // every 60 ms of frame time over 1.5 s
  CHECK(steps_with_boxes > 10);
  const port::CsvTable boxes = port::read_csv((fs::path(dir.file("replay")) / "static_boxes.csv").string());
  CHECK(boxes.header == std::vector<std::string>{"t_s", "id", "x_min_m", "y_min_m", "z_min_m",
                                                 "x_max_m", "y_max_m", "z_max_m"});
  CHECK(boxes.rows.size() > 10);
}

TEST_CASE("dodge-replay refuses bad input with one line and leaves no output", "[closed_loop]") {
  dodge::test::TempDir dir;
  const world::Scenario s = short_crossing();
  run(s, 3, dir.file("run"), true);
  const fs::path frames = fs::path(dir.file("run")) / "frames";
  // A pose file that ends before the last frame.
  std::ofstream(frames / "poses.csv") << "t_s,px,py,pz,qw,qx,qy,qz\n0,0,0,1.2,1,0,0,0\n0.5,0,0,1.2,1,0,0,0\n";
  const std::string err = dir.file("stderr.txt");
  const std::string cmd = std::string(DODGE_REPLAY_EXE) + " --input '" + frames.string() +
                          "' --out '" + dir.file("replay") + "' 2> '" + err + "'";
  CHECK(std::system(cmd.c_str()) != 0);
  const std::string message = slurp(err);
  CHECK_THAT(message, Catch::Contains("poses.csv: no pose for frame time"));
  CHECK(std::count(message.begin(), message.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(dir.file("replay")));
  CHECK_FALSE(fs::exists(dir.file("replay") + ".partial"));
}

TEST_CASE("the planner gets the flight envelope, not the room's walls, unless told", "[params]") {
  world::Scenario s = short_crossing();  // room (-1, -3, 0) .. (8, 3, 3), radius 0.4
  const PipelineParams base;
  SECTION("by default: the floor clearance and the maximum altitude only") {
    const plan::WorkspaceBox box = pipeline_params_for(s, base).mpc.workspace;
    CHECK(box.min_w == Vec3(-param::kInf, -param::kInf, 0.3));
    CHECK(box.max_w == Vec3(param::kInf, param::kInf, 3.0 - 0.4));
  }
  SECTION("the known room: all six sides, shrunk by the radius") {
    const plan::WorkspaceBox box = pipeline_params_for(s, base, WorkspaceKnowledge::KnownRoom).mpc.workspace;
    CHECK(box.min_w == Vec3(-1 + 0.4, -3 + 0.4, 0.3));
    CHECK(box.max_w == Vec3(8 - 0.4, 3 - 0.4, 3.0 - 0.4));
  }
  SECTION("a geofence narrows the envelope where it is tighter") {
    s.geofence.enabled = true;
    s.geofence.min_w = Vec3(-0.5, -2.0, 0.0);
    s.geofence.max_w = Vec3(7.5, 2.0, 2.2);
    const plan::WorkspaceBox box = pipeline_params_for(s, base).mpc.workspace;
    CHECK(box.min_w == Vec3(-0.5, -2.0, 0.3));
    CHECK(box.max_w == Vec3(7.5, 2.0, 2.2));
    const plan::WorkspaceBox known = pipeline_params_for(s, base, WorkspaceKnowledge::KnownRoom).mpc.workspace;
    CHECK(known.min_w == Vec3(-0.5, -2.0, 0.3));
    CHECK(known.max_w == Vec3(7.5, 2.0, 2.2));
  }
  CHECK(ok(validate(pipeline_params_for(s, base))));
}

TEST_CASE("the parameters file round-trips and names its mistakes", "[params]") {
  dodge::test::TempDir dir;
  PipelineParams p;
  p.detector.obstacle_height_threshold_m = 0.45;
  p.tracker.num_relevant = 3;
  p.tracker.coast_sigma_accel_xy_mps2 = 0.7;
  p.tracker.max_coast_s = 3.5;
  p.tracker.cut_box_shift_min_depth_m = 1.5;
  p.tracker.far_cut_vertical_sigma_m = 0.45;
  p.tracker.side_cut_inner_edge = true;
  p.map.enabled = false;
  p.map.cell_size_m = 0.2;
  p.map.window_side_cells = 96;
  p.map.min_hits = 3;
  p.map.keep_time_s = 7.5;
  p.map.clear_margin_m = 0.25;
  p.map.min_return_pixels = 5;
  p.map.query_radius_m = 3.5;
  p.mpc.weights.goal_terminal = 5.5;
  p.mpc.workspace.min_w = Vec3(-1, -2, 0.3);
  p.mpc.limits.max_vxy_mps = 2.4;
  p.mpc.yaw_look_at_max_offset_rad = 0.5;
  p.mpc.static_obstacles.enabled = false;
  p.mpc.static_obstacles.faces_per_stage = 6;
  p.mpc.static_obstacles.margin_m = 0.15;
  p.mpc.static_obstacles.search_radius_m = 2.5;
  p.mpc.static_obstacles.slack_l1 = 5e3;
  p.mpc.static_obstacles.slack_quadratic = 250.0;
  params::write_pipeline_params(dir.file("p.yaml"), p);
  const PipelineParams q = params::read_pipeline_params(dir.file("p.yaml"));
  CHECK(q.detector.obstacle_height_threshold_m == 0.45);
  CHECK(q.tracker.num_relevant == 3);
  CHECK(q.tracker.coast_sigma_accel_xy_mps2 == 0.7);
  CHECK(q.tracker.max_coast_s == 3.5);
  CHECK(q.tracker.cut_box_shift_min_depth_m == 1.5);
  CHECK(q.tracker.far_cut_vertical_sigma_m == 0.45);
  CHECK(q.tracker.side_cut_inner_edge);
  CHECK_FALSE(q.map.enabled);
  CHECK(q.map.cell_size_m == 0.2);
  CHECK(q.map.window_side_cells == 96);
  CHECK(q.map.min_hits == 3);
  CHECK(q.map.keep_time_s == 7.5);
  CHECK(q.map.clear_margin_m == 0.25);
  CHECK(q.map.min_return_pixels == 5);
  CHECK(q.map.query_radius_m == 3.5);
  CHECK(q.mpc.weights.goal_terminal == 5.5);
  CHECK(q.mpc.workspace.min_w == Vec3(-1, -2, 0.3));
  CHECK(q.mpc.workspace.max_w == p.mpc.workspace.max_w);
  CHECK(q.mpc.limits.max_vxy_mps == 2.4);
  CHECK(q.mpc.yaw_look_at_max_offset_rad == 0.5);
  CHECK(q.mpc.yaw_look_at_far_m == p.mpc.yaw_look_at_far_m);
  CHECK(q.mpc.fov.half_angle_vertical_rad == p.mpc.fov.half_angle_vertical_rad);
  CHECK_FALSE(q.mpc.static_obstacles.enabled);
  CHECK(q.mpc.static_obstacles.faces_per_stage == 6);
  CHECK(q.mpc.static_obstacles.margin_m == 0.15);
  CHECK(q.mpc.static_obstacles.search_radius_m == 2.5);
  CHECK(q.mpc.static_obstacles.slack_l1 == 5e3);
  CHECK(q.mpc.static_obstacles.slack_quadratic == 250.0);
  CHECK(q.camera.fx == p.camera.fx);

  const auto error_of = [&](const std::string& text) -> std::string {
    std::ofstream(dir.file("bad.yaml")) << text;
    try {
      params::read_pipeline_params(dir.file("bad.yaml"));
    } catch (const params::YamlError& e) {
      return e.what();
    }
    return "no error";
  };
  CHECK_THAT(error_of("detector: {near_mm: 0.3}\n"), Catch::Contains("bad.yaml:1: detector.near_mm: unknown key"));
  CHECK_THAT(error_of("mpc:\n  weights:\n    goal: 1\n"), Catch::Contains(":3: mpc.weights.goal: unknown key"));
  // The experiments removed in issue 22 (docs/tuning.md) are unknown keys now.
  for (const char* removed : {"far_cut_range_sigma_m", "cut_box_nominal_width_m", "cut_box_shift_centre",
                              "max_coast_near_s", "coast_near_range_m"})
    CHECK_THAT(error_of(std::string("tracker:\n  ") + removed + ": 0\n"),
               Catch::Contains(std::string("bad.yaml:2: tracker.") + removed + ": unknown key"));
  CHECK_THAT(error_of("tracker: {confirm_hits: many}\n"), Catch::Contains("tracker.confirm_hits: expected a number"));
  CHECK_THAT(error_of("tracker: {prediction_covariance: magic}\n"),
             Catch::Contains("expected one of paper_eq8, exact_kalman, got 'magic'"));
  CHECK_THAT(error_of("detector: {bin_size_m: -5}\n"),
             Catch::Contains("bad.yaml:1: detector.bin_size_m: expected a value in (0, inf), got -5"));
  CHECK_THAT(error_of("detector: {far_m: 4}\n"),
             Catch::Contains("detector.far_m: is set from camera.max_range_m: set it there"));
  CHECK_THAT(error_of("detector: {front_quantile: 0.6, back_quantile: 0.5}\n"),
             Catch::Contains("detector: rejected by the component's validate()"));
  CHECK_THAT(error_of("camera: {min_range_m: 6}\n"), Catch::Contains("camera: rejected by the component's validate()"));
  CHECK_THAT(error_of("planner: {}\n"), Catch::Contains("planner: unknown key"));
  CHECK_THAT(error_of("map: {cell_size: 0.2}\n"), Catch::Contains("map.cell_size: unknown key"));
  CHECK_THAT(error_of("map: {min_hits: 0}\n"), Catch::Contains("map.min_hits: expected a value in [1, inf), got 0"));
  CHECK_THAT(error_of("mpc:\n  workspace: {min_w: [-.inf, 0, 0.3], max_w: [.inf, 0, 3]}\n"),
             Catch::Contains("mpc: rejected by the component's validate()"));
}
