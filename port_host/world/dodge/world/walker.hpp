#pragma once
// A walking person: an upright ellipsoid moving along a waypoint path at constant speed.
// It stands at the first waypoint until start_delay_s, then walks; with `loop` it walks back
// to the first waypoint and round again (two waypoints: back and forth), without it it stops
// at the last waypoint.
#include <vector>

#include "dodge/types.hpp"

namespace dodge::world {

struct WalkerSpec {
  std::vector<Vec3> waypoints;             // ellipsoid centre positions, world frame, m
  double speed_mps = 1.2;
  Vec3 semi_axes = Vec3(0.4, 0.4, 0.9);    // the paper's human: (a, b, c), a along the heading
  bool loop = true;
  double start_delay_s = 0.0;
};

struct WalkerState {
  Vec3 center = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  double yaw_rad = 0.0;  // heading of the ellipsoid's a axis
};

class Walker {
 public:
  // Throws std::invalid_argument for fewer than one waypoint, a non-positive speed or
  // semi-axis, non-finite values or a negative delay.
  explicit Walker(WalkerSpec spec);

  WalkerState state_at(double t_s) const;
  const WalkerSpec& spec() const { return spec_; }

 private:
  WalkerSpec spec_;
  std::vector<double> cumulative_m_;  // path length at the start of each segment
  double path_length_m_ = 0.0;
};

}  // namespace dodge::world
