#pragma once
// The `onboard:` section of the parameter file (the rest of the file belongs to the core's
// parameter loader): where the drone and the pose input are, the log, the cores, the safety
// thresholds and the start-up limits. Every key is optional (defaults below); an unknown key
// is an error naming the file and line.
#include <cstdint>
#include <string>

#include "dodge/pipeline/pipeline.hpp"
#include "safety/safety_policy.hpp"

namespace dodge::onboard {

struct OnboardConfig {
  std::string drone_address = "192.168.42.1";
  std::uint16_t discovery_port = 44444;
  std::uint16_t d2c_port = 43210;
  std::string link_bind = "0.0.0.0";  // address of the d2c socket (tests: 127.0.0.1)
  std::string pose_bind = "0.0.0.0";
  std::uint16_t pose_port = 47800;
  double pose_max_age_s = 0.2;
  std::string log_path = "dodge-onboard.log";  // empty: no log
  int log_depth_every = 1;
  int camera_cpu = 0;
  int control_cpu = 1;
  int min_battery_percent = 30;
  double settings_timeout_s = 5.0;
  double inputs_timeout_s = 10.0;
  double take_off_timeout_s = 10.0;
  double land_timeout_s = 30.0;
  SafetyThresholds safety;
};

// Reads the onboard section of path. False with a one-line "file:line: key: problem" on error.
bool read_onboard_config(const std::string& path, OnboardConfig& out, std::string& error);

// The pipeline sections (detector, tracker, mpc, camera) of the same file, read by the core's
// parameter loader with `onboard` as a section it leaves alone. False with a one-line
// "file:line: key: problem" on error; `out` is untouched then.
bool read_pipeline_sections(const std::string& path, PipelineParams& out, std::string& error);

// "x,y,z" in metres; false unless three finite numbers.
bool parse_goal(const std::string& text, Vec3& out);

}  // namespace dodge::onboard
