#pragma once
// Synthetic scenes for the tracker tests: ground-truth walkers seen by a fixed or panning
// D435-like camera, turned into Detections with seeded noise (the detector is not involved).
#include <cmath>
#include <random>

#include "dodge/detect/detection.hpp"
#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/track/field_of_view.hpp"
#include "dodge/track/tracker.hpp"

namespace dodge::test {

inline CameraIntrinsics d435_intrinsics() {  // 848 × 480, 87° × 58°
  CameraIntrinsics k;
  k.fx = 424.0 / std::tan(deg_to_rad(43.5));
  k.fy = 240.0 / std::tan(deg_to_rad(29.0));
  k.cx = 423.5;
  k.cy = 239.5;
  return k;
}
inline constexpr int kWidth = 848;
inline constexpr int kHeight = 480;
inline constexpr double kFrameDt = 1.0 / 60.0;

inline PoseEstimate camera_pose(double t_s, double yaw = 0.0, const Vec3& p = Vec3(0, 0, 1.0)) {
  PoseEstimate pose;
  pose.t_s = t_s;
  pose.p_w = p;
  pose.q_wb = quaternion_from_euler(EulerZyx{0.0, 0.0, yaw});
  return pose;
}

struct Walker {
  Vec3 p0 = Vec3::Zero();  // position at t = 0 (box centre)
  Vec3 v = Vec3::Zero();
  Vec3 size = Vec3(0.4, 0.5, 1.7);
  Vec3 at(double t) const { return p0 + v * t; }
};

// Detection of a box at p with noise σp (position) and σs (size) drawn from rng (σ = 0: exact).
inline Detection make_detection(double t_s, const Vec3& p, const Vec3& size, const PoseEstimate& pose,
                                double sigma_p, double sigma_s, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Detection d;
  d.t_s = t_s;
  const double sp = sigma_p > 0.0 ? sigma_p : 0.05;  // covariance the detector would report
  const double ss = sigma_s > 0.0 ? sigma_s : 0.05;
  d.p_w = p;
  d.size_w = size;
  if (sigma_p > 0.0) d.p_w += sigma_p * Vec3(n01(rng), n01(rng), n01(rng));
  if (sigma_s > 0.0) {
    d.size_w += sigma_s * Vec3(n01(rng), n01(rng), n01(rng));
    d.size_w = d.size_w.cwiseMax(0.05);
  }
  d.sigma_p_w = Mat3::Identity() * sp * sp;
  d.sigma_s = Mat3::Identity() * ss * ss;
  const Vec3 los = p - pose.p_w;
  d.yaw_w = std::atan2(los.y(), los.x());
  d.p_b = pose.q_wb.conjugate() * los;
  d.size_b = size;
  return d;
}

inline bool visible(const Vec3& p, const PoseEstimate& pose) {
  TrackerParams params;
  params.fov_margin_px = 0.0;
  return in_field_of_view(p, make_camera_view(pose, d435_intrinsics(), kWidth, kHeight), params);
}

// Index of the track whose id is `id`, or −1.
inline int find_track(const TrackList& tracks, int id) {
  for (int i = 0; i < tracks.size(); ++i)
    if (tracks[i].id == id) return i;
  return -1;
}

// The confirmed track nearest to p within `radius`, or −1.
inline int nearest_confirmed(const TrackList& tracks, const Vec3& p, double radius) {
  int best = -1;
  double best_d = radius;
  for (int i = 0; i < tracks.size(); ++i) {
    if (!tracks[i].confirmed()) continue;
    const double d = (tracks[i].p_w() - p).norm();
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

}  // namespace dodge::test
