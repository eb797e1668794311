#pragma once
// Validation of everything that crosses into the core (docs/design.md "Status, not exceptions").
// Each entry point calls these first and returns Status::InvalidInput, changing nothing, when
// one fails.
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge {

// Non-null pixels, 1 <= width <= 848, 1 <= height <= 480, stride >= width, finite time.
Status validate(const DepthImageView& image);
// Finite, positive focal lengths; finite principal point.
Status validate(const CameraIntrinsics& intrinsics);
// Finite time and position, unit quaternion (to 1e-6), SPD position covariance, and an SPD
// full-state covariance when has_gamma.
Status validate(const PoseEstimate& pose);
// Finite time and state, SPD covariance.
Status validate(const MavState& state);
// Finite position (and yaw when has_yaw).
Status validate(const Goal& goal);

}  // namespace dodge
