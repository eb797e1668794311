// One parameter file feeds dodge-onboard: its `onboard:` section (read_onboard_config) and the
// core's sections (read_pipeline_sections). Each reader must accept the other's sections and
// still reject what is wrong in its own, naming the file.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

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

TEST_CASE("the pilot's flight envelope sets the MPC's workspace", "[unit]") {
  using dodge::Vec3;
  using dodge::onboard::FlightEnvelope;
  using dodge::onboard::workspace_for;
  TempDir dir;
  std::string error;
  const dodge::plan::WorkspaceBox defaults;

  SECTION("floor clearance and maximum altitude: only the z sides") {
    const std::string path = dir.write("e.yaml", std::string(kBoth) +
                                                     "flight_envelope:\n"
                                                     "  floor_clearance_m: 0.5\n"
                                                     "  max_altitude_m: 2.2\n");
    PipelineParams params;
    REQUIRE(read_pipeline_sections(path, params, error));
    CHECK(params.mpc.workspace.min_w == Vec3(defaults.min_w.x(), defaults.min_w.y(), 0.5));
    CHECK(params.mpc.workspace.max_w == Vec3(defaults.max_w.x(), defaults.max_w.y(), 2.2));
    CHECK(params.mpc.collision_probability == 0.01);  // the rest of the file still applies
    OnboardConfig config;  // and the onboard reader accepts the section next to its own
    CHECK(read_onboard_config(path, config, error));
  }
  SECTION("a geofence bounds x and y, and z where it is tighter") {
    const std::string path = dir.write("g.yaml",
                                       "flight_envelope:\n"
                                       "  max_altitude_m: 2.5\n"
                                       "  geofence: {min: [-2, -3, 0], max: [10, 3, 2.0]}\n");
    PipelineParams params;
    REQUIRE(read_pipeline_sections(path, params, error));
    CHECK(params.mpc.workspace.min_w == Vec3(-2, -3, defaults.min_w.z()));
    CHECK(params.mpc.workspace.max_w == Vec3(10, 3, 2.0));
  }
  SECTION("without the section: mpc.workspace's defaults, floor 0.3 m, ceiling 3 m") {
    PipelineParams params;
    REQUIRE(read_pipeline_sections(dir.write("n.yaml", kBoth), params, error));
    CHECK(params.mpc.workspace.min_w == defaults.min_w);
    CHECK(params.mpc.workspace.max_w == defaults.max_w);
    const FlightEnvelope envelope;
    CHECK(workspace_for(envelope).min_w == defaults.min_w);
    CHECK(workspace_for(envelope).max_w == defaults.max_w);
  }
  SECTION("mistakes are named and change nothing") {
    PipelineParams params;
    params.mpc.dt_s = 0.07;
    const auto fails = [&](const char* name, const std::string& text, const char* what) {
      INFO(text);
      CHECK_FALSE(read_pipeline_sections(dir.write(name, text), params, error));
      CHECK(error.find(name) != std::string::npos);
      CHECK(error.find(what) != std::string::npos);
    };
    fails("inverted.yaml", "flight_envelope:\n  floor_clearance_m: 2\n  max_altitude_m: 1\n",
          "max_altitude_m");
    fails("typo.yaml", "flight_envelope:\n  max_altitude: 2\n", "max_altitude");
    fails("fence.yaml", "flight_envelope:\n  geofence: {min: [0, 0, 0], max: [5, -1, 3]}\n", "geofence");
    fails("both.yaml", "flight_envelope:\n  max_altitude_m: 2\nmpc:\n  workspace:\n    max_w: [5, 5, 2]\n",
          "mpc.workspace is set too");
    CHECK(params.mpc.dt_s == 0.07);
  }
}

namespace {
// Walks the onboard table (config/onboard_params.def) and makes, for every number row, the
// values just outside its declared range: below a finite lower bound, above a finite upper one,
// and .inf where the range is open at infinity (a finite parameter).
class OutOfRange {
 public:
  struct Case {
    std::string key, value;
  };
  std::vector<Case> cases;
  int rows = 0;

  template <class T>
  void number(const char* key, const T&, const char*, dodge::param::Lower lo, dodge::param::Upper hi,
              const char*) {
    ++rows;
    const double step = std::is_integral_v<T> ? 1.0 : 1e-3;
    if (std::isfinite(lo.value)) add(key, lo.inclusive ? lo.value - step : lo.value);
    if (std::isfinite(hi.value)) add(key, hi.inclusive ? hi.value + step : hi.value);
    else cases.push_back({key, ".inf"});
  }
  template <class T>
  void derived(const char*, const T&, const char*, dodge::param::Lower, dodge::param::Upper,
               const char*, const char*) {}
  void flag(const char*, bool, const char*) {}
  void text(const char*, const std::string&, const char*) {}
  template <class S> void flat_section(const char*, const S& s, const char*) { visit_params(*this, s); }

 private:
  void add(const char* key, double v) {
    std::ostringstream text;
    text << v;
    cases.push_back({key, text.str()});
  }
};
}  // namespace

TEST_CASE("every onboard row's range is enforced, naming file, line and key in one line", "[unit]") {
  OutOfRange walk;
  visit_params(walk, static_cast<const OnboardConfig&>(OnboardConfig{}));
  REQUIRE(walk.rows == 15);  // the table's number rows, the three safety thresholds among them
  REQUIRE(walk.cases.size() >= static_cast<std::size_t>(walk.rows));
  TempDir dir;
  for (const OutOfRange::Case& c : walk.cases) {
    const std::string text = "onboard:\n  " + c.key + ": " + c.value + "\n";
    INFO(text);
    OnboardConfig config;
    config.pose_port = 1234;  // must survive a failed read
    std::string error;
    CHECK_FALSE(read_onboard_config(dir.write("r.yaml", text), config, error));
    CHECK(error.find("r.yaml:2: onboard." + c.key + ": ") != std::string::npos);
    CHECK(error.find('\n') == std::string::npos);
    CHECK(config.pose_port == 1234);
  }
}

TEST_CASE("onboard values at their bounds and text rows are read as given", "[unit]") {
  TempDir dir;
  const std::string path = dir.write("b.yaml",
                                     "onboard:\n"
                                     "  drone_address: 10.0.0.7\n"
                                     "  log_path: ''\n"
                                     "  pose_port: 65535\n"
                                     "  d2c_port: 0\n"
                                     "  camera_cpu: -1\n"
                                     "  min_battery_percent: 100\n"
                                     "  hover_depth_age_s: 0.05\n"
                                     "  land_input_age_s: 2.5\n");
  OnboardConfig config;
  std::string error;
  REQUIRE(read_onboard_config(path, config, error));
  CHECK(config.drone_address == "10.0.0.7");
  CHECK(config.log_path.empty());
  CHECK(config.pose_port == 65535);  // not wrapped: 65536 is the range test's
  CHECK(config.d2c_port == 0);
  CHECK(config.camera_cpu == -1);
  CHECK(config.min_battery_percent == 100);
  CHECK(config.safety.hover_depth_age_s == 0.05);
  CHECK(config.safety.land_input_age_s == 2.5);
  CHECK(config.safety.hover_pose_age_s == dodge::onboard::SafetyThresholds{}.hover_pose_age_s);
  const std::string inverted = dir.write("i.yaml", "onboard:\n  land_input_age_s: 0.15\n");
  CHECK_FALSE(read_onboard_config(inverted, config, error));
  CHECK(error.find("i.yaml:2: onboard.land_input_age_s: must be longer than the hover thresholds") !=
        std::string::npos);
}
