#pragma once
// The synthetic depth camera: renders a Scene into a uint16 depth image in millimetres (0 = no
// data), as the RealSense D435 delivers it, for given pinhole intrinsics and camera pose.
//
// Frames (docs/design.md "Conventions"): the camera is the body frame of PoseEstimate (p_w, q_wb): x along the
// optical axis, y left, z up. Pixel (u, v), u right and v down, looks along
// R_WB (1, -(u - cx) / fx, -(v - cy) / fy); the reported depth is the hit's distance along the
// optical axis. Without noise a pixel holds that depth rounded to the millimetre (0 where the
// ray meets nothing, or beyond 65.535 m).
//
// Usage:
//   sim::Scene scene; scene.add_room(-1, 8, -4, 4, 3); scene.add_person(3.0, 0.5);
//   sim::DepthImage image(848, 480);
//   std::mt19937_64 rng(seed);
//   sim::render(scene, intrinsics, pose, noise, rng, image);   // image.view() -> detector
// render() allocates nothing once the image has its size.
//
// How: the planes row by row (plane_raster.hpp), then each other primitive over its screen
// bounds (object_raster.hpp), both as a z-buffer over exact depths; then the measurement
// (depth_noise.hpp). The result is what casting every pixel's ray at every primitive
// (ray_intersect.hpp) gives, which the tests check.
#include <cstdint>
#include <random>
#include <vector>

#include "dodge/status.hpp"
#include "dodge/types.hpp"
#include "sim/depth_noise.hpp"
#include "sim/scene.hpp"

namespace dodge::sim {

struct RenderInfo {
  int pixels_hit = 0;       // rays that met a primitive
  int pixels_dropped = 0;   // valid hits the noise model set to 0
};

class DepthImage;
Status render(const Scene& scene, const CameraIntrinsics& intrinsics, const PoseEstimate& pose,
              const DepthNoise& noise, std::mt19937_64& rng, DepthImage& out, RenderInfo& info,
              SimdKernel kernel = SimdKernel::Auto);

// An owned depth image with its ground truth: the exact depth (metres, +inf where nothing was
// hit; held as float, the z-buffer's precision: within 1e-6 relative of the double ray cast) and the id of the primitive each pixel shows (-1: none).
class DepthImage {
 public:
  DepthImage() = default;
  DepthImage(int width, int height) { resize(width, height); }
  void resize(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }
  std::uint16_t depth_mm(int u, int v) const { return depth_mm_[index(u, v)]; }
  std::uint16_t& depth_mm(int u, int v) { return depth_mm_[index(u, v)]; }
  double exact_depth_m(int u, int v) const { return static_cast<double>(exact_m_[index(u, v)]); }
  int label(int u, int v) const { return label_[index(u, v)]; }
  const std::uint16_t* data() const { return depth_mm_.data(); }
  std::uint16_t* data() { return depth_mm_.data(); }
  // A borrowed view for the core (stride = width).
  DepthImageView view(double t_s = 0.0) const;

 private:
  friend Status render(const Scene&, const CameraIntrinsics&, const PoseEstimate&,
                       const DepthNoise&, std::mt19937_64&, DepthImage&, RenderInfo&, SimdKernel);
  std::size_t index(int u, int v) const {
    return static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(u);
  }
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint16_t> depth_mm_;
  std::vector<float> exact_m_;
  std::vector<std::int16_t> label_;
  std::vector<std::uint8_t> edge_band_;  // scratch: pixels beside a depth edge
  std::vector<float> noise_rows_;        // scratch: a row of edge flags (portable kernel)
  std::vector<std::int32_t> noise_ints_; // scratch: a row of millimetres and one of hit flags
  std::vector<double> ray_a_, ray_b_;     // scratch: per-column and per-row ray directions
  std::vector<float> ray_a_f_;            // ray_a_ as float
};

// Renders `scene` into `out` (whose size must be set). InvalidInput, `out` unchanged, when the
// image is empty, the intrinsics or pose are invalid or the noise parameters are nonsense.
// `rng` is only drawn from when noise.enabled. The overload with RenderInfo (declared above)
// also reports counts, and takes the kernel (simd_kernel.hpp: the same image from each).
Status render(const Scene& scene, const CameraIntrinsics& intrinsics, const PoseEstimate& pose,
              const DepthNoise& noise, std::mt19937_64& rng, DepthImage& out);

}  // namespace dodge::sim
