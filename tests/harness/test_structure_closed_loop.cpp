// Walls seen only by the camera (issue 18): the shipped partition, l_corridor, doorway and
// furniture scenarios flown closed loop with the default pipeline and no known workspace reach
// the goal without a collision. Full 848 x 480 frames and up to 30 s of 1 kHz plant per run:
// [slow].
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>

#include "dodge/harness/closed_loop.hpp"
#include "support/temp_dir.hpp"

using namespace dodge;
using namespace dodge::harness;

namespace {

world::Scenario shipped(const char* name) {
  const char* root = std::getenv("DODGE_SOURCE_DIR");
  REQUIRE(root != nullptr);
  return world::load_scenario(
      (std::filesystem::path(root) / "harness" / "scenarios" / (std::string(name) + ".yaml"))
          .string());
}

}  // namespace

TEST_CASE("a partition, a corridor's corner, a door and furniture seen only by the camera",
          "[closed_loop][slow]") {
  const char* name = GENERATE("partition", "l_corridor", "doorway", "furniture");
  const world::Scenario s = shipped(name);
  const PipelineParams params = pipeline_params_for(s, PipelineParams{});
  // The planner is told no wall: only the floor clearance and the maximum altitude.
  REQUIRE(params.mpc.workspace.max_w.x() > 1e8);
  REQUIRE(params.mpc.workspace.min_w.y() < -1e8);
  dodge::test::TempDir dir;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    INFO(name << " seed " << seed);
    RunOptions options;
    options.out_dir = dir.file(std::string(name) + "-" + std::to_string(seed));
    const RunResult r = run_closed_loop(s, params, seed, options);
    CHECK(r.goal_reached);
    CHECK_FALSE(r.collision);
    CHECK(r.min_separation_m > s.mav.radius_m);
  }
}
