#pragma once
// An obstacle predicted over the MPC horizon: what the tracker hands the planner (eqs. 8, 9).
// Stage k = 0 is the prediction time itself; k = 1..num_stages are k * dt later.
#include "dodge/fixed_vector.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct PredictedObstacle {
  int id = -1;                     // the track id
  bool dynamic = true;             // the tracker's static/dynamic label
  Vec3 semi_axes = Vec3::Zero();   // (a, b, c) = (√3/2)(l, w, h) (eq. 9), without the MAV radius
  double yaw_w = 0.0;              // R_o = Rz(yaw_w): the ellipsoid's a axis in W
  Vec3 v_w = Vec3::Zero();         // velocity estimate
  int num_stages = 0;              // N
  double dt_s = 0.0;               // stage spacing
  double t0_s = 0.0;               // time of stage 0
  bool coasting = false;           // unmatched in the latest frame (e.g. out of the view)
  double last_matched_t_s = 0.0;   // when a detection last confirmed it
  Vec3 p_w[kMaxHorizon + 1];       // predicted mean position per stage
  Mat3 sigma_p_w[kMaxHorizon + 1]; // predicted position covariance per stage (eq. 8, erratum 2)
};

// The K most relevant obstacles, for the MPC.
using PredictedObstacleList = FixedVector<PredictedObstacle, kMaxMpcObstacles>;
// Every confirmed track, for logging and display.
using PredictedTrackList = FixedVector<PredictedObstacle, kMaxTracks>;
// The MAV's positions to rank obstacles against: one (held over the horizon) or one per stage
// k = 0..N (the last plan).
using MavPath = FixedVector<Vec3, kMaxHorizon + 1>;

}  // namespace dodge
