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

// The pilot's flight envelope, the `flight_envelope:` section of the same file. A real flight
// knows no room: what bounds the MAV's centre is a clearance above the floor (z = 0 of the pose
// frame), a maximum altitude and, optionally, a geofence box; walls and furniture are avoided
// from the depth images. The envelope is the MPC's workspace box (mpc.workspace): a file sets
// one or the other. Defaults: mpc.workspace's.
struct FlightEnvelope {
  double floor_clearance_m = plan::WorkspaceBox{}.min_w.z();
  double max_altitude_m = plan::WorkspaceBox{}.max_w.z();
  bool has_geofence = false;
  Vec3 geofence_min_w = Vec3::Zero();  // the box the MAV's centre stays in
  Vec3 geofence_max_w = Vec3::Zero();
};

// mpc.workspace for an envelope: z from the floor clearance to the maximum altitude, x and y
// unbounded (plan::WorkspaceBox's "no side") unless a geofence narrows them; a geofence's z
// sides narrow the altitude band where they are tighter.
plan::WorkspaceBox workspace_for(const FlightEnvelope& envelope);

// The pipeline sections (detector, tracker, mpc, camera) of the same file, read by the core's
// parameter loader with `onboard` and `flight_envelope` as sections it leaves alone; a
// `flight_envelope` section then sets mpc.workspace (workspace_for). False with a one-line
// "file:line: key: problem" on error; `out` is untouched then.
bool read_pipeline_sections(const std::string& path, PipelineParams& out, std::string& error);

// "x,y,z" in metres; false unless three finite numbers.
bool parse_goal(const std::string& text, Vec3& out);

}  // namespace dodge::onboard
