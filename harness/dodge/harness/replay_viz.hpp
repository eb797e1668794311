#pragma once
// dodge-replay --viz: per frame, the colour-mapped depth image with the detections' boxes and
// the tracks' ids (projected into the image), beside the U-depth map with its POI cells and
// regions and a top view of the static map around the camera (its cells, the boxes handed to
// the MPC, the tracks). OpenCV drawing, PNG output.
#include <string>

#include "dodge/pipeline/pipeline.hpp"

namespace dodge::harness {

// Writes `path` (PNG). Throws std::runtime_error when it cannot be written.
void write_overlay(const std::string& path, const DepthImageView& depth_mm,
                   const CameraIntrinsics& intrinsics, const PoseEstimate& camera_pose,
                   const Pipeline& pipeline);

}  // namespace dodge::harness
