#pragma once
// A walking person: an upright ellipsoid moving along a waypoint path.
// It stands at the first waypoint until start_delay_s, then walks; with `loop` it walks back
// to the first waypoint and round again (two waypoints: back and forth), without it it stops
// at the last waypoint. People do not reverse instantly: on every segment the walker
// accelerates from a stand at turn_accel_mps2 to speed_mps and slows to a stand at the next
// waypoint (a short segment is a triangle profile that never reaches speed_mps). A
// turn_accel_mps2 of 0 is the idealised walker that moves at speed_mps from the first instant
// and reverses its velocity in no time at a waypoint.
#include <vector>

#include "dodge/types.hpp"

namespace dodge::world {

struct WalkerSpec {
  std::vector<Vec3> waypoints;             // ellipsoid centre positions, world frame, m
  double speed_mps = 1.2;
  Vec3 semi_axes = Vec3(0.4, 0.4, 0.9);    // the paper's human: (a, b, c), a along the heading
  bool loop = true;
  double start_delay_s = 0.0;
  // Walking start and stop deceleration of adults is ~1-2 m/s^2 (a 180-degree turn at
  // 1.2 m/s then takes ~1.6 s); 1.5 stands for it. 0: instantaneous speed changes.
  double turn_accel_mps2 = 1.5;
};

struct WalkerState {
  Vec3 center = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw_rad = 0.0;  // heading of the ellipsoid's a axis
};

class Walker {
 public:
  // Throws std::invalid_argument for fewer than one waypoint, a non-positive speed or
  // semi-axis, a negative acceleration, non-finite values or a negative delay.
  explicit Walker(WalkerSpec spec);

  WalkerState state_at(double t_s) const;
  const WalkerSpec& spec() const { return spec_; }
  // Time to walk the whole path once (one lap with `loop`), s.
  double path_duration_s() const { return path_duration_s_; }

 private:
  // One leg between two waypoints: its time profile (stand - ramp - cruise - ramp - stand).
  struct Segment {
    Vec3 start, direction;  // direction is a unit vector (zero for a zero-length segment)
    double length_m = 0.0;
    double start_time_s = 0.0;   // from the start of the lap
    double duration_s = 0.0;
    double peak_speed_mps = 0.0; // speed_mps, or less on a segment too short to reach it
    double ramp_s = 0.0;         // duration of each acceleration ramp (0 for instant changes)
  };
  // Distance along the segment and speed tau seconds after its start.
  void along(const Segment& seg, double tau_s, double& distance_m, double& speed_mps) const;

  WalkerSpec spec_;
  std::vector<Segment> segments_;
  double path_duration_s_ = 0.0;
};

}  // namespace dodge::world
