// One parameter file feeds dodge-onboard: its `onboard:` section (read_onboard_config) and the
// core's sections (read_pipeline_sections). Each reader must accept the other's sections and
// still reject what is wrong in its own, naming the file.
#include <catch2/catch.hpp>

#include <string>

#include "config/onboard_config.hpp"
#include "support/temp_dir.hpp"

using dodge::PipelineParams;
using dodge::onboard::OnboardConfig;
using dodge::onboard::read_onboard_config;
using dodge::onboard::read_pipeline_sections;
using dodge::test::TempDir;

namespace {
const char* kBoth =
    "onboard:\n"
    "  pose_port: 47999\n"
    "  min_battery_percent: 45\n"
    "mpc:\n"
    "  collision_probability: 0.01\n"
    "  limits:\n"
    "    max_vxy_mps: 1.1\n"
    "tracker:\n"
    "  gate_chi2: 20.0\n";
}  // namespace

TEST_CASE("one file gives both the onboard settings and the pipeline parameters", "[unit]") {
  TempDir dir;
  const std::string path = dir.write("p.yaml", kBoth);
  OnboardConfig config;
  std::string error;
  REQUIRE(read_onboard_config(path, config, error));
  CHECK(config.pose_port == 47999);
  CHECK(config.min_battery_percent == 45);

  PipelineParams params;
  REQUIRE(read_pipeline_sections(path, params, error));
  CHECK(params.mpc.collision_probability == 0.01);
  CHECK(params.mpc.limits.max_vxy_mps == 1.1);
  CHECK(params.tracker.gate_chi2 == 20.0);
  const PipelineParams defaults;
  CHECK(params.detector.near_m == defaults.detector.near_m);  // absent sections keep defaults
}

TEST_CASE("the pipeline reader still rejects unknown sections and bad values", "[unit]") {
  TempDir dir;
  PipelineParams params;
  params.mpc.dt_s = 0.07;  // must survive a failed read
  std::string error;

  const std::string typo = dir.write("typo.yaml", std::string(kBoth) + "trackr:\n  x: 1\n");
  CHECK_FALSE(read_pipeline_sections(typo, params, error));
  CHECK(error.find("typo.yaml") != std::string::npos);
  CHECK(error.find("trackr") != std::string::npos);

  const std::string bad = dir.write("bad.yaml", "mpc:\n  collision_probability: 1.5\n");
  CHECK_FALSE(read_pipeline_sections(bad, params, error));
  CHECK(error.find("bad.yaml") != std::string::npos);
  CHECK(error.find("mpc") != std::string::npos);

  CHECK_FALSE(read_pipeline_sections(dir.file("missing.yaml"), params, error));
  CHECK(error.find("missing.yaml") != std::string::npos);
  CHECK(params.mpc.dt_s == 0.07);
}

TEST_CASE("the onboard reader rejects an unknown onboard key, naming it", "[unit]") {
  TempDir dir;
  const std::string path = dir.write("o.yaml", "onboard:\n  pose_prot: 1\n");
  OnboardConfig config;
  std::string error;
  CHECK_FALSE(read_onboard_config(path, config, error));
  CHECK(error.find("o.yaml") != std::string::npos);
  CHECK(error.find("pose_prot") != std::string::npos);
}
