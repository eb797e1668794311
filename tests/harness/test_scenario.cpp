// Scenario YAML: the documented schema parses, every mistake is named with file, line and key.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "dodge/math/angles.hpp"
#include "dodge/params/yaml_reader.hpp"
#include "dodge/world/scenario.hpp"
#include "support/temp_dir.hpp"

using namespace dodge;
using namespace dodge::world;
using dodge::params::YamlError;

namespace {

const std::string kValid = R"(name: test_lab
duration_s: 20
world: {bounds_min: [-1, -4, 0], bounds_max: [9, 4, 3]}
mav: {start: [0, 0, 1.2], start_yaw_deg: 90, goal: [8, 0, 1.2], max_speed_mps: 2.0}
static_obstacles:
  - {type: box, center: [4, 3, 1], size: [1, 0.5, 2], yaw_deg: 30}
  - {type: cylinder, center: [5, -2, 1.5], radius: 0.3, height: 3}
walkers:
  - waypoints: [[3, -3, 0.9], [3, 3, 0.9]]
    speed_mps: 1.2
    loop: true
    start_delay_s: 1.5
  - waypoints: [[6, 3, 0.9]]
    semi_axes: [0.3, 0.3, 0.8]
sensor: {width: 424, height: 240, fx: 215, fy: 215, noise: false}
estimator: {sigma_p_m: 0.02}
disturbance: {accel_sigma_mps2: 0.5, correlation_time_s: 1.0}
)";

std::string error_of(const std::string& text) {
  dodge::test::TempDir dir;
  const std::string path = dir.write("scenario.yaml", text);
  try {
    load_scenario(path);
  } catch (const YamlError& e) {
    const std::string msg = e.what();
    // Every message starts with the file name.
    CHECK(msg.rfind(path, 0) == 0);
    return msg.substr(path.size());
  }
  FAIL("no error for:\n" << text);
  return "";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("a complete scenario parses with every field", "[scenario]") {
  dodge::test::TempDir dir;
  const Scenario s = load_scenario(dir.write("s.yaml", kValid));
  CHECK(s.name == "test_lab");
  CHECK(s.duration_s == 20.0);
  CHECK(s.bounds_min == Vec3(-1, -4, 0));
  CHECK(s.mav.start_yaw_rad == Approx(kPi / 2));
  CHECK(s.mav.max_speed_mps == 2.0);
  CHECK(s.mav.radius_m == 0.4);
  CHECK(s.mav.goal_tolerance_m == 0.3);
  REQUIRE(s.static_obstacles.size() == 2);
  CHECK(s.static_obstacles[0].kind == StaticKind::Box);
  CHECK(s.static_obstacles[0].yaw_rad == Approx(deg_to_rad(30)));
  CHECK(s.static_obstacles[1].kind == StaticKind::Cylinder);
  CHECK(s.static_obstacles[1].radius_m == 0.3);
  REQUIRE(s.walkers.size() == 2);
  CHECK(s.walkers[0].waypoints.size() == 2);
  CHECK(s.walkers[0].start_delay_s == 1.5);
  CHECK(s.walkers[0].semi_axes == Vec3(0.4, 0.4, 0.9));  // the paper's human by default
  CHECK(s.walkers[1].semi_axes == Vec3(0.3, 0.3, 0.8));
  CHECK(s.sensor.width == 424);
  CHECK(s.sensor.cx == 211.5);  // centred unless given
  CHECK_FALSE(s.sensor.noise);
  CHECK(s.estimator.sigma_p_m == 0.02);
  CHECK(s.estimator.sigma_v_mps == 0.05);
  CHECK(s.disturbance.accel_sigma_mps2 == Vec3::Constant(0.5));
}

TEST_CASE("a minimal scenario takes the documented defaults", "[scenario]") {
  dodge::test::TempDir dir;
  const Scenario s = load_scenario(dir.write("s.yaml", R"(name: empty
duration_s: 5
world: {bounds_min: [0, 0, 0], bounds_max: [5, 5, 3]}
mav: {start: [1, 1, 1], goal: [4, 4, 1]}
)"));
  CHECK(s.walkers.empty());
  CHECK(s.static_obstacles.empty());
  CHECK(s.sensor.width == 848);
  CHECK(s.sensor.fx == 430.0);
  CHECK(s.sensor.rate_hz == 60.0);
  CHECK(s.sensor.noise);
  CHECK(s.estimator.sigma_angle_deg == 0.5);
}

TEST_CASE("scenario errors name the line, the key and the problem", "[scenario]") {
  SECTION("missing file") {
    CHECK_THROWS_WITH(load_scenario("/nonexistent/x.yaml"),
                      Catch::Contains("/nonexistent/x.yaml: cannot open"));
  }
  SECTION("syntax error") {
    CHECK_THAT(error_of("name: [unclosed\n"), Catch::StartsWith(":"));
  }
  SECTION("unknown top-level key") {
    CHECK_THAT(error_of(kValid + "walkres: []\n"),
               Catch::Contains(":18: walkres: unknown key"));
  }
  SECTION("misspelt nested key") {
    CHECK_THAT(error_of(replace(kValid, "speed_mps: 1.2", "sped_mps: 1.2")),
               Catch::Contains(":10: walkers[0].sped_mps: unknown key"));
  }
  SECTION("missing required key") {
    CHECK_THAT(error_of(replace(kValid, "duration_s: 20\n", "")),
               Catch::Contains("missing required key 'duration_s'"));
  }
  SECTION("wrong type") {
    CHECK_THAT(error_of(replace(kValid, "speed_mps: 1.2", "speed_mps: fast")),
               Catch::Contains("walkers[0].speed_mps: expected a number, got 'fast'"));
  }
  SECTION("non-finite number") {
    CHECK_THAT(error_of(replace(kValid, "duration_s: 20", "duration_s: .nan")),
               Catch::Contains("duration_s: must be finite"));
  }
  SECTION("bad vector") {
    CHECK_THAT(error_of(replace(kValid, "goal: [8, 0, 1.2]", "goal: [8, 0]")),
               Catch::Contains("mav.goal: expected [x, y, z]"));
  }
  SECTION("goal outside the world") {
    CHECK_THAT(error_of(replace(kValid, "goal: [8, 0, 1.2]", "goal: [12, 0, 1.2]")),
               Catch::Contains("mav.goal: must lie inside the world bounds"));
  }
  SECTION("inverted bounds") {
    CHECK_THAT(error_of(replace(kValid, "bounds_max: [9, 4, 3]", "bounds_max: [9, -5, 3]")),
               Catch::Contains("world.bounds_max: must be greater than bounds_min"));
  }
  SECTION("unknown obstacle type") {
    CHECK_THAT(error_of(replace(kValid, "type: box", "type: sphere")),
               Catch::Contains("static_obstacles[0].type: expected box or cylinder, got 'sphere'"));
  }
  SECTION("cylinder without radius") {
    CHECK_THAT(error_of(replace(kValid, "radius: 0.3, ", "")),
               Catch::Contains("static_obstacles[1]: missing required key 'radius'"));
  }
  SECTION("negative speed") {
    CHECK_THAT(error_of(replace(kValid, "speed_mps: 1.2", "speed_mps: -1")),
               Catch::Contains("walkers[0].speed_mps: must be > 0"));
  }
  SECTION("walker without waypoints") {
    CHECK_THAT(error_of(replace(kValid, "waypoints: [[6, 3, 0.9]]", "waypoints: []")),
               Catch::Contains("walkers[1].waypoints: needs at least one waypoint"));
  }
  SECTION("boolean") {
    CHECK_THAT(error_of(replace(kValid, "loop: true", "loop: sometimes")),
               Catch::Contains("walkers[0].loop: expected true or false"));
  }
  SECTION("image beyond the core's capacity") {
    CHECK_THAT(error_of(replace(kValid, "width: 424", "width: 1280")),
               Catch::Contains("sensor.width: must be in 1..848"));
  }
  SECTION("inverted geofence") {
    CHECK_THAT(error_of(kValid + "geofence: {min: [0, -1, 0], max: [9, -2, 3]}\n"),
               Catch::Contains("geofence.max: must be greater than min on every axis"));
  }
  SECTION("goal outside the geofence") {
    CHECK_THAT(error_of(kValid + "geofence: {min: [-1, -1, 0], max: [5, 1, 3]}\n"),
               Catch::Contains("mav.goal: must lie inside the geofence"));
  }
  SECTION("misspelt geofence key") {
    CHECK_THAT(error_of(kValid + "geofence: {min: [-1, -1, 0], maxi: [9, 1, 3]}\n"),
               Catch::Contains("geofence: missing required key 'max'"));
  }
  SECTION("not a map") {
    CHECK_THAT(error_of("- just\n- a list\n"), Catch::Contains("expected a map"));
  }
}

TEST_CASE("the optional geofence is read as the box the MAV's centre stays in", "[scenario]") {
  dodge::test::TempDir dir;
  const Scenario without = load_scenario(dir.write("a.yaml", kValid));
  CHECK_FALSE(without.geofence.enabled);
  const Scenario with =
      load_scenario(dir.write("b.yaml", kValid + "geofence: {min: [-0.5, -2, 0.5], max: [8.5, 2, 2.5]}\n"));
  REQUIRE(with.geofence.enabled);
  CHECK(with.geofence.min_w == Vec3(-0.5, -2, 0.5));
  CHECK(with.geofence.max_w == Vec3(8.5, 2, 2.5));
}

TEST_CASE("every shipped scenario parses", "[scenario]") {
  const char* root = std::getenv("DODGE_SOURCE_DIR");
  REQUIRE(root != nullptr);
  const std::filesystem::path dir = std::filesystem::path(root) / "harness" / "scenarios";
  REQUIRE(std::filesystem::is_directory(dir));
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path());
    const Scenario s = load_scenario(entry.path().string());
    CHECK(s.name == entry.path().stem().string());
    ++count;
  }
  CHECK(count >= 7);
}
