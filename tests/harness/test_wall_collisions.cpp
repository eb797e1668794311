// Walls count: with no walls handed to the planner the MAV may touch one, and the scorer must
// say so. The separation is to the nearest surface of an obstacle or a side wall;
// what it was to is named in the run's result and in summary.json.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dodge/harness/run_metrics.hpp"
#include "dodge/harness/summary.hpp"
#include "support/temp_dir.hpp"

using namespace dodge;
using namespace dodge::harness;
using dodge::world::Scenario;
using dodge::world::World;

namespace {

// A 10 x 4 x 3 m room with a yawed box (static 0) in its middle and one person standing at
// (8, 1) (walker 1); the MAV radius is the paper's 0.4 m.
Scenario room_with_box() {
  Scenario s;
  s.name = "walls";
  s.duration_s = 10;
  s.bounds_min = Vec3(0, -2, 0);
  s.bounds_max = Vec3(10, 2, 3);
  s.mav.start = Vec3(1, 0, 1.2);
  s.mav.goal = Vec3(9, 0, 1.2);
  world::StaticObstacleSpec box;
  box.kind = world::StaticKind::Box;
  box.center = Vec3(5, 0, 1.0);
  box.size = Vec3(0.2, 2.0, 2.0);
  box.yaw_rad = 0.5;
  s.static_obstacles.push_back(box);
  world::WalkerSpec w;
  w.waypoints = {Vec3(8, 1, 0.9)};
  s.walkers.push_back(w);
  return s;
}

// Holds the MAV at p for `steps` plant steps of 1 ms.
RunResult hold_at(const World& world, const Vec3& p, int steps = 10) {
  RunResult r;
  RunMonitor m(world, r);
  for (int k = 0; k < steps; ++k) m.on_plant_step(k * 1e-3, p, Vec3::Zero());
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("a side wall closer than the MAV radius is a collision with the wall", "[unit]") {
  const World world(room_with_box());
  const RunResult r = hold_at(world, Vec3(2.0, 1.7, 1.2));  // 0.3 m from the y = 2 wall
  CHECK(r.collision);
  CHECK(r.min_separation_m == Approx(0.3));
  CHECK(r.min_separation_to == "wall");
  REQUIRE(r.collided_with.size() == 1);
  CHECK(r.collided_with[0] == "wall");
  // The box and the person are farther: the obstacles-only minimum says so.
  CHECK(r.min_obstacle_separation_m > 1.0);
}

TEST_CASE("floor and ceiling closer than the radius are no collision", "[unit]") {
  // The radius is the rotors' horizontal reach; the flight envelope lets the centre fly 0.3 m
  // over the floor, and an altitude limit 0.4 m under the ceiling is overshot by centimetres.
  const World world(room_with_box());
  SECTION("0.3 m under the ceiling") {
    const RunResult r = hold_at(world, Vec3(2.0, 0.0, 2.7));
    CHECK_FALSE(r.collision);
    CHECK(r.min_wall_clearance_m == Approx(0.3));
  }
  SECTION("0.3 m over the floor") {
    const RunResult r = hold_at(world, Vec3(2.0, 0.0, 0.3));
    CHECK_FALSE(r.collision);
    CHECK(r.min_separation_m > 0.4);
    CHECK(r.min_wall_clearance_m == Approx(0.3));  // the room box's clearance keeps both
  }
}

TEST_CASE("a wall farther than the radius is no collision, and the nearest thing is named",
          "[unit]") {
  const World world(room_with_box());
  SECTION("in the open: the wall is nearest") {
    const RunResult r = hold_at(world, Vec3(2.0, 1.0, 1.2));
    CHECK_FALSE(r.collision);
    CHECK(r.min_separation_m == Approx(1.0));
    CHECK(r.min_separation_to == "wall");
  }
  SECTION("next to the yawed box: static 0, measured to its rotated face") {
    // The box's x face normal is (cos 0.5, sin 0.5); 0.3 m out from that face's centre.
    const Vec3 n(std::cos(0.5), std::sin(0.5), 0.0);
    const RunResult r = hold_at(world, Vec3(5, 0, 1.0) + (0.1 + 0.3) * n);
    CHECK(r.collision);
    CHECK(r.min_separation_m == Approx(0.3));
    CHECK(r.min_separation_to == "static 0");
    CHECK(r.collided_with == std::vector<std::string>{"static 0"});
  }
  SECTION("next to the person: walker 1 (obstacle ids: static objects first)") {
    const RunResult r = hold_at(world, Vec3(8, 0.5, 0.9));
    CHECK(r.min_separation_to == "walker 1");
    CHECK(r.collision);
  }
}

TEST_CASE("a MAV between a person and a wall has touched both", "[unit]") {
  Scenario s = room_with_box();
  s.walkers[0].waypoints = {Vec3(8, 1.0, 0.9)};
  const World world(s);
  // 0.3 m from the y = 2 wall, 0.3 m from the person's 0.4 m semi-axis at y = 1.
  const RunResult r = hold_at(world, Vec3(8, 1.7, 0.9));
  CHECK(r.collision);
  CHECK(r.collided_with.size() == 2);
  const Summary sum = summarise("walls", {r});
  CHECK(sum.wall_collisions == 1);
  CHECK_THAT(sum.failed_runs.at(0), Catch::Contains("collision with") && Catch::Contains("wall") &&
                                        Catch::Contains("walker 1"));
}

TEST_CASE("summary.json lists every run with what its minimum separation was to", "[unit]") {
  const World world(room_with_box());
  std::vector<RunResult> runs = {hold_at(world, Vec3(2.0, 1.7, 1.2)), hold_at(world, Vec3(8, 0.5, 0.9)),
                                 hold_at(world, Vec3(2.0, 0.0, 1.2))};
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].seed = i + 1;
  Summary s = summarise("walls", runs);
  s.known_workspace = true;
  s.room_min_w = world.scenario().bounds_min;
  s.room_max_w = world.scenario().bounds_max;
  CHECK(s.collisions == 2);
  CHECK(s.wall_collisions == 1);
  REQUIRE(s.run_lines.size() == 3);
  CHECK(s.run_lines[1].min_separation_to == "walker 1");
  dodge::test::TempDir dir;
  write_summary_json(dir.file("summary.json"), s);
  const std::string text = slurp(dir.file("summary.json"));
  CHECK_THAT(text, Catch::Contains("\"known_workspace\": true"));
  CHECK_THAT(text, Catch::Contains("\"room\": {\"min\": [0, -2, 0], \"max\": [10, 2, 3]}"));
  CHECK_THAT(text, Catch::Contains("\"geofence\": null"));
  CHECK_THAT(text, Catch::Contains("\"wall_collisions\": 1"));
  CHECK_THAT(text, Catch::Contains("{\"seed\": 1, \"collision\": true, \"collided_with\": [\"wall\"]"));
  CHECK_THAT(text, Catch::Contains("\"min_separation_to\": \"walker 1\""));
  CHECK_THAT(text, Catch::Contains("{\"seed\": 3, \"collision\": false, \"collided_with\": []"));
  CHECK_THAT(format_summary_table(s), Catch::Contains("walls known to the planner"));
}
