#pragma once
// A simulation scenario: the workspace, the MAV's start and goal, static obstacles, walkers,
// and optional sensor, estimator and disturbance settings. Read from YAML by load_scenario()
// (harness/scenarios/README.md documents the schema).
#include <string>
#include <vector>

#include "dodge/types.hpp"
#include "dodge/world/estimator.hpp"
#include "dodge/world/plant.hpp"
#include "dodge/world/walker.hpp"

namespace dodge::world {

enum class StaticKind : unsigned char { Box, Cylinder };

struct StaticObstacleSpec {
  StaticKind kind = StaticKind::Box;
  Vec3 center = Vec3::Zero();   // box: its centre; cylinder: the centre of its axis
  Vec3 size = Vec3::Ones();     // box: full edge lengths, m
  double radius_m = 0.0;        // cylinder
  double height_m = 0.0;        // cylinder
  double yaw_rad = 0.0;         // box
};

struct MavSpec {
  Vec3 start = Vec3::Zero();
  double start_yaw_rad = 0.0;
  Vec3 goal = Vec3::Zero();
  double max_speed_mps = 1.5;
  double radius_m = 0.4;          // collision radius (the paper's r)
  double goal_tolerance_m = 0.3;  // a run ends when the MAV is this close to the goal
};

// The D435 as the renderer models it (defaults from the issue: 848x480, f = 430, 60 Hz).
struct SensorSpec {
  int width = 848;
  int height = 480;
  double fx = 430.0;
  double fy = 430.0;
  double cx = 423.5;  // (width - 1) / 2 unless given
  double cy = 239.5;
  double rate_hz = 60.0;
  bool noise = true;
};

// A box the MAV's centre must stay in, as a pilot sets it on a real flight (the MPC's
// workspace rows); the run is not ended by leaving it.
struct Geofence {
  bool enabled = false;
  Vec3 min_w = Vec3::Zero();
  Vec3 max_w = Vec3::Zero();
};

struct Scenario {
  std::string name;
  std::string source_file;
  double duration_s = 30.0;
  Vec3 bounds_min = Vec3::Zero();
  Vec3 bounds_max = Vec3::Zero();
  Geofence geofence;  // optional
  MavSpec mav;
  std::vector<StaticObstacleSpec> static_obstacles;
  std::vector<WalkerSpec> walkers;
  SensorSpec sensor;
  EstimatorParams estimator;
  GustParams disturbance;
};

// Reads and validates a scenario; throws dodge::params::YamlError with "file:line: key: problem".
Scenario load_scenario(const std::string& path);

}  // namespace dodge::world
