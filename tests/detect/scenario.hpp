#pragma once
// Rendered scenes for the detector's tests: a D435-like camera 1.2 m above the floor of a room
// whose walls are beyond the 5 m range, and people modelled as the issue asks (ellipsoids with
// semi-axes 0.4, 0.4, 0.9 standing on the floor).
#include <cmath>
#include <memory>
#include <random>

#include "dodge/detect/u_depth_detector.hpp"
#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "sim/depth_renderer.hpp"

namespace dodge::test {

inline CameraIntrinsics d435_848x480() { return CameraIntrinsics{430.0, 430.0, 424.0, 240.0}; }
inline CameraIntrinsics d435_640x480() { return CameraIntrinsics{385.0, 385.0, 320.0, 240.0}; }

inline constexpr double kCameraHeight = 1.2;
inline constexpr double kPersonRadius = 0.4;
inline constexpr double kPersonHeight = 1.8;

inline PoseEstimate camera_pose(double roll = 0.0, double pitch = 0.0, double yaw = 0.0,
                                const Vec3& p = Vec3(0.0, 0.0, kCameraHeight)) {
  PoseEstimate pose;
  pose.p_w = p;
  pose.q_wb = quaternion_from_euler(EulerZyx{roll, pitch, yaw});
  pose.sigma_p_w = Mat3::Identity() * 1e-4;
  return pose;
}

// Floor, a ceiling at 3 m and walls 7 m ahead, 2 m behind and 7 m to either side: all beyond
// the detector's 5 m range wherever the camera looks forward.
inline void add_far_room(sim::Scene& scene) { scene.add_room(-2.0, 7.0, -7.0, 7.0, 3.0); }

// Where a person stands: horizontal range from the camera and bearing (left positive).
struct Placement {
  double range_m = 3.0;
  double bearing_rad = 0.0;
  Vec3 center_w() const {
    return Vec3(range_m * std::cos(bearing_rad), range_m * std::sin(bearing_rad),
                0.5 * kPersonHeight);
  }
};

inline int add_person(sim::Scene& scene, const Placement& p) {
  const Vec3 c = p.center_w();
  return scene.add_person(c.x(), c.y(), kPersonRadius, kPersonHeight);
}

// The largest bearing at which a person at range r is wholly inside the horizontal FOV, with
// a margin of a few pixels.
inline double max_bearing_rad(const CameraIntrinsics& k, int width, double range_m) {
  const double half_fov = std::atan((width - 1 - k.cx) / k.fx);
  return half_fov - std::asin(kPersonRadius / range_m) - deg_to_rad(2.0);
}

struct Frame {
  sim::DepthImage image;
  CameraIntrinsics intrinsics;
  PoseEstimate pose;
};

inline std::unique_ptr<Frame> render_frame(const sim::Scene& scene, const CameraIntrinsics& k,
                                           int width, int height, const PoseEstimate& pose,
                                           bool noisy, unsigned long seed = 1) {
  auto frame = std::make_unique<Frame>();
  frame->image.resize(width, height);
  frame->intrinsics = k;
  frame->pose = pose;
  sim::DepthNoise noise;
  noise.enabled = noisy;
  std::mt19937_64 rng(seed);
  REQUIRE(sim::render(scene, k, pose, noise, rng, frame->image) == Status::Ok);
  return frame;
}

// The non-structure detection nearest to p_w (nullptr when there is none).
inline const Detection* nearest_obstacle(const DetectionList& list, const Vec3& p_w) {
  const Detection* best = nullptr;
  for (const Detection& d : list) {
    if (d.structure) continue;
    if (!best || (d.p_w - p_w).norm() < (best->p_w - p_w).norm()) best = &d;
  }
  return best;
}

inline int count_obstacles(const DetectionList& list) {
  int n = 0;
  for (const Detection& d : list) n += d.structure ? 0 : 1;
  return n;
}

// The bound on the centre error.
inline double centre_tolerance(double range_m) { return 0.10 + 0.02 * range_m; }

}  // namespace dodge::test
