#pragma once
// camera.yaml of the replay layout (harness/README.md): image size, pinhole intrinsics, the
// depth unit, the frame rate and an optional camera-to-body transform.
#include <string>

#include "dodge/types.hpp"

namespace dodge::port {

struct CameraConfig {
  int width = 0;
  int height = 0;
  CameraIntrinsics intrinsics;
  double depth_scale_m = 0.001;  // metres per PNG unit, as librealsense reports it
  double rate_hz = 0.0;          // frame rate; frame times come from it when there is no frames.csv
  // The camera's pose in the body frame (both in dodge's camera convention, x along the
  // optical axis): p_b = R_bc p_c + t_bc. Identity: the camera is the body.
  Eigen::Quaterniond q_bc = Eigen::Quaterniond::Identity();
  Vec3 t_bc = Vec3::Zero();
};

// Throws dodge::params::YamlError naming the file, line and key.
CameraConfig read_camera_config(const std::string& path);
// Writes atomically (throws std::runtime_error on failure).
void write_camera_config(const std::string& path, const CameraConfig& config);

// The camera's pose from the body's: p_wc = p_wb + R_wb t_bc, R_wc = R_wb R_bc; the position
// covariance is carried over unchanged (the mount is known exactly).
PoseEstimate camera_pose(const PoseEstimate& body, const CameraConfig& config);

}  // namespace dodge::port
