// The structure scenarios can be flown: a path from the start to the goal exists for the MAV's
// sphere (radius from the scenario) that keeps clear of every static object and side wall and
// stays in the flight envelope (0.3 m over the floor, the radius under the ceiling). Walkers
// move and are left out. A breadth-first search over a 0.1 m grid of the room.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <string>
#include <vector>

#include "dodge/world/scenario.hpp"
#include "dodge/world/world.hpp"

using namespace dodge;
using namespace dodge::world;

namespace {

constexpr double kCellM = 0.1;
constexpr double kFloorClearanceM = 0.3;

std::string scenario_path(const std::string& name) {
  const char* root = std::getenv("DODGE_SOURCE_DIR");
  REQUIRE(root != nullptr);
  return (std::filesystem::path(root) / "harness" / "scenarios" / (name + ".yaml")).string();
}

// True if a free path of grid cells joins the start's cell to a cell within the goal tolerance.
bool goal_reachable(const Scenario& s) {
  const World world(s);
  const std::vector<ObstacleState> statics = [&] {
    std::vector<ObstacleState> all = world.obstacles_at(0.0), out;
    for (const ObstacleState& o : all)
      if (o.kind != ObstacleKind::Walker) out.push_back(o);
    return out;
  }();
  const double r = s.mav.radius_m;
  const Vec3 lo = s.bounds_min, hi = s.bounds_max;
  const int nx = static_cast<int>((hi.x() - lo.x()) / kCellM) + 1;
  const int ny = static_cast<int>((hi.y() - lo.y()) / kCellM) + 1;
  const int nz = static_cast<int>((hi.z() - lo.z()) / kCellM) + 1;
  const auto centre = [&](int i, int j, int k) -> Vec3 { return lo + kCellM * Vec3(i, j, k); };
  const auto free = [&](const Vec3& p) {
    if (p.z() < lo.z() + kFloorClearanceM || p.z() > hi.z() - r) return false;
    if (world.side_wall_clearance(p) < r) return false;
    for (const ObstacleState& o : statics)
      if (World::separation(o, p) < r) return false;
    return true;
  };
  const auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * ny + j) * nx + i; };
  std::vector<char> seen(static_cast<std::size_t>(nx) * ny * nz, 0);
  const Vec3 start_cell = (s.mav.start - lo) / kCellM;
  const int si = static_cast<int>(std::lround(start_cell.x())), sj = static_cast<int>(std::lround(start_cell.y())),
            sk = static_cast<int>(std::lround(start_cell.z()));
  REQUIRE(free(centre(si, sj, sk)));
  std::deque<std::array<int, 3>> queue{{si, sj, sk}};
  seen[index(si, sj, sk)] = 1;
  const int steps[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  while (!queue.empty()) {
    const auto [i, j, k] = queue.front();
    queue.pop_front();
    if ((centre(i, j, k) - s.mav.goal).norm() <= s.mav.goal_tolerance_m) return true;
    for (const auto& d : steps) {
      const int a = i + d[0], b = j + d[1], c = k + d[2];
      if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz || seen[index(a, b, c)]) continue;
      seen[index(a, b, c)] = 1;
      if (free(centre(a, b, c))) queue.push_back({a, b, c});
    }
  }
  return false;
}

}  // namespace

TEST_CASE("the structure scenarios leave the MAV a way to the goal", "[unit]") {
  for (const char* name : {"partition", "doorway", "l_corridor", "furniture"}) {
    INFO(name);
    const Scenario s = load_scenario(scenario_path(name));
    CHECK(s.mav.max_speed_mps == 1.5);
    CHECK(s.mav.start.z() == 1.2);
    CHECK(goal_reachable(s));
  }
}

TEST_CASE("the search finds no way where there is none", "[unit]") {
  SECTION("a MAV wider than the door (1.2 m) cannot pass the doorway's wall") {
    Scenario s = load_scenario(scenario_path("doorway"));
    s.mav.radius_m = 0.65;
    CHECK_FALSE(goal_reachable(s));
  }
  SECTION("the partition made as wide as the room") {
    Scenario s = load_scenario(scenario_path("partition"));
    s.static_obstacles.at(0).size.y() = 8.0;
    CHECK_FALSE(goal_reachable(s));
  }
}
