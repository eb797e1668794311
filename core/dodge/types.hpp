#pragma once
// The vocabulary of the core's inputs: depth frames, camera intrinsics, pose and state
// estimates and the goal. Frames and units follow docs/design.md "Conventions":
// world W = x forward, y left, z up; body B = camera (x optical axis, y left, z up);
// pixels (u right, v down) from the top-left corner; depth in millimetres, 0 = no data.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "dodge/capacity.hpp"

namespace dodge {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateCovariance = Eigen::Matrix<double, kStateDim, kStateDim>;
using InputVector = Eigen::Matrix<double, kInputDim, 1>;

// Indices into StateVector x = [px py pz vx vy vz phi theta psi].
enum StateIndex : int { kPx = 0, kPy, kPz, kVx, kVy, kVz, kPhi, kTheta, kPsi };
// Indices into InputVector u = [phi_c theta_c vz_c psi_rate_c].
enum InputIndex : int { kPhiCmd = 0, kThetaCmd, kVzCmd, kPsiRateCmd };

// A borrowed uint16 depth image in millimetres. The core never owns or copies the pixels.
struct DepthImageView {
  const std::uint16_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;   // elements (not bytes) from the start of one row to the next, >= width
  double t_s = 0.0; // capture time, seconds, on the same clock as the pose estimates

  std::uint16_t at(int u, int v) const { return data[v * stride + u]; }
};

// Pinhole intrinsics of the depth image, in pixels.
struct CameraIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

// The body (camera) pose in the world at time t_s with its uncertainty, from the VIO.
struct PoseEstimate {
  double t_s = 0.0;
  Vec3 p_w = Vec3::Zero();                           // body origin in W, metres
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  // rotates B vectors into W
  Mat3 sigma_p_w = Mat3::Identity() * 1e-4;          // position covariance, m^2
  bool has_gamma = false;                            // gamma below is valid
  StateCovariance gamma = StateCovariance::Identity();  // optional full-state covariance
};

// The MAV's state estimate for the MPC: mean x and covariance Gamma (eq. 10's x0 ~ N(x, Gamma)).
struct MavState {
  double t_s = 0.0;
  StateVector x = StateVector::Zero();
  StateCovariance gamma = StateCovariance::Identity() * 1e-4;

  Vec3 p_w() const { return x.segment<3>(kPx); }
  Vec3 v_w() const { return x.segment<3>(kVx); }
};

// Where the MAV should go. The yaw is free unless has_yaw.
struct Goal {
  Vec3 p_w = Vec3::Zero();
  bool has_yaw = false;
  double yaw = 0.0;
  // Look toward p_w: the yaw reference is the bearing to it, not the plan's direction of motion
  // (a route's waypoint round a wall: the way ahead in view, so the FOV rows admit it).
  bool look_toward = false;
};

}  // namespace dodge
