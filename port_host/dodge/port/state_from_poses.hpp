#pragma once
// The MAV state estimate at a time from a recorded pose track, for the tools that replay a
// recording open loop (dodge-replay, dodge-budget, dodge-golden): the recording holds poses
// (position, attitude, Σp) but not the velocity and full covariance the MPC needs.
#include "dodge/port/pose_track.hpp"
#include "dodge/types.hpp"

namespace dodge::port {

// Position and attitude (ZYX Euler) from the pose at t_s; velocity by a central difference of
// the positions 50 ms either side (zero when either lies outside the track); covariance: the
// pose's Σp, the simulator estimator's default velocity (0.05 m/s) and attitude (0.5 deg)
// variances. Throws std::runtime_error (PoseTrack::at) when no pose covers t_s.
MavState state_from_poses(const PoseTrack& poses, double t_s);

}  // namespace dodge::port
