#pragma once
// A depth camera, a detector and a static map for the map's tests: renders a sim::Scene at a
// pose, detects, and updates the map with the frame, the detections and the given tracks.
#include <memory>
#include <random>

#include "dodge/detect/u_depth_detector.hpp"
#include "dodge/map/static_map.hpp"
#include "dodge/math/rotation.hpp"
#include "sim/depth_renderer.hpp"
#include "sim/scene.hpp"

namespace dodge::test {

inline constexpr int kRigWidth = 848;
inline constexpr int kRigHeight = 480;
inline CameraIntrinsics rig_intrinsics() { return CameraIntrinsics{430.0, 430.0, 424.0, 240.0}; }

inline PoseEstimate rig_pose(double t_s, const Vec3& p_w = Vec3(0.0, 0.0, 1.2), double yaw = 0.0) {
  PoseEstimate pose;
  pose.t_s = t_s;
  pose.p_w = p_w;
  pose.q_wb = quaternion_from_euler(EulerZyx{0.0, 0.0, yaw});
  pose.sigma_p_w = Mat3::Identity() * 1e-4;
  return pose;
}

// A confirmed static track, settled (static since long before t = 0): a box of `size` (l, w, h)
// centred at p_w.
inline Track static_track(int id, const Vec3& p_w, const Vec3& size, double yaw = 0.0) {
  Track t;
  t.born_t_s = -100.0;
  t.id = id;
  t.status = TrackStatus::Confirmed;
  t.motion = MotionLabel::Static;
  t.x.segment<3>(kTrackP) = p_w;
  t.x.segment<3>(kTrackS) = size;
  t.yaw_w = yaw;
  return t;
}

struct MapRig {
  explicit MapRig(const StaticMapParams& params = StaticMapParams{})
      : detector(std::make_unique<UDepthDetector>()), map(std::make_unique<StaticMap>(params)),
        image(kRigWidth, kRigHeight) {}

  // Renders the scene (noise from `seed` when noisy), detects and updates the map.
  Status frame(const sim::Scene& scene, const PoseEstimate& pose, const TrackList& tracks = {},
               bool noisy = false, unsigned long seed = 1) {
    render(scene, pose, noisy, seed);
    return update(pose, tracks);
  }
  void render(const sim::Scene& scene, const PoseEstimate& pose, bool noisy, unsigned long seed) {
    sim::DepthNoise noise;
    noise.enabled = noisy;
    std::mt19937_64 rng(seed);
    sim::render(scene, rig_intrinsics(), pose, noise, rng, image);
  }
  // Detects on the image as rendered and updates the map.
  Status update(const PoseEstimate& pose, const TrackList& tracks) {
    detector->detect(image.view(pose.t_s), rig_intrinsics(), pose, detections);
    return map->update(image.view(pose.t_s), rig_intrinsics(), detector->u_map(),
                       detector->depth_bins(), detections, tracks, pose);
  }
  const StaticCell* cell_at(double x_w, double y_w) const {
    const double s = map->params().cell_size_m;
    const auto ix = static_cast<std::int32_t>(std::floor(x_w / s));
    const auto iy = static_cast<std::int32_t>(std::floor(y_w / s));
    const StaticCell& c = map->slot(map->slot_of(ix, iy));
    return c.occupied && c.ix == ix && c.iy == iy ? &c : nullptr;
  }

  std::unique_ptr<UDepthDetector> detector;
  std::unique_ptr<StaticMap> map;
  sim::DepthImage image;
  DetectionList detections;
};

}  // namespace dodge::test
