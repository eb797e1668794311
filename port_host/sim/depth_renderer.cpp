#include "sim/depth_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/validate.hpp"
#include "sim/object_raster.hpp"
#include "sim/plane_raster.hpp"
#include "sim/ray_intersect.hpp"

namespace dodge::sim {
namespace {

// Rows per band: 32 rows of 848 pixels are 109 kB of depths and 54 kB of labels, which stay in
// a core's L2 cache from the rasterisers to the measurement.
constexpr int kBandRows = 32;

}  // namespace

void DepthImage::resize(int width, int height) {
  width_ = std::max(0, width);
  height_ = std::max(0, height);
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  depth_mm_.assign(n, 0);
  exact_m_.assign(n, static_cast<float>(kNoHit));
  label_.assign(n, -1);
  edge_band_.assign(n, 0);
  noise_rows_.assign(static_cast<std::size_t>(width_), 0.0f);
  noise_ints_.assign(2 * static_cast<std::size_t>(width_), 0);
  ray_a_.assign(static_cast<std::size_t>(width_), 0.0);
  ray_a_f_.assign(static_cast<std::size_t>(width_), 0.0f);
  ray_b_.assign(static_cast<std::size_t>(height_), 0.0);
}

DepthImageView DepthImage::view(double t_s) const {
  DepthImageView v;
  v.data = depth_mm_.data();
  v.width = width_;
  v.height = height_;
  v.stride = width_;
  v.t_s = t_s;
  return v;
}

Status render(const Scene& scene, const CameraIntrinsics& intrinsics, const PoseEstimate& pose,
              const DepthNoise& noise, std::mt19937_64& rng, DepthImage& out) {
  RenderInfo info;
  return render(scene, intrinsics, pose, noise, rng, out, info);
}

Status render(const Scene& scene, const CameraIntrinsics& k, const PoseEstimate& pose,
              const DepthNoise& noise, std::mt19937_64& rng, DepthImage& out, RenderInfo& info,
              SimdKernel kernel) {
  const int w = out.width_, h = out.height_;
  if (w <= 0 || h <= 0 || !ok(validate(k)) || !ok(validate(pose)) || !valid(noise))
    return Status::InvalidInput;
  if (scene.size() > 32767) return Status::InvalidInput;  // labels are int16

  info = RenderInfo{};
  for (int u = 0; u < w; ++u) {
    out.ray_a_[u] = -((u - k.cx) / k.fx);
    out.ray_a_f_[u] = static_cast<float>(out.ray_a_[u]);
  }
  for (int v = 0; v < h; ++v) out.ray_b_[v] = -((v - k.cy) / k.fy);
  RasterTarget target;
  target.width = w;
  target.height = h;
  target.ray_a = out.ray_a_.data();
  target.ray_b = out.ray_b_.data();
  target.ray_a_f = out.ray_a_f_.data();
  target.depth_m = out.exact_m_.data();
  target.label = out.label_.data();
  target.r_wb = pose.q_wb.normalized().toRotationMatrix();
  target.p_w = pose.p_w;
  target.k = k;

  // One draw per frame (noise on): the frame's key for the per-pixel generator.
  const std::uint64_t key = noise.enabled ? rng() : 0;
  FrameMeasurer measurer(out.exact_m_.data(), w, h, noise, k.fx, key, out.edge_band_.data(),
                         out.noise_rows_.data(), out.noise_ints_.data(), out.depth_mm_.data(),
                         kernel);
  // In bands of rows: planes, objects, then the measurement of the rows the band completes,
  // while the band's depths are still in cache (a whole frame's 1.6 MB of floats is not:
  // measuring after rasterising read it back from memory). Every pixel is the same as drawing
  // the whole image first: the rasterisers' pixels do not depend on the other rows, and the
  // measurer's steps wait for the rows they read.
  for (int v0 = 0; v0 < h; v0 += kBandRows) {
    target.row_begin = v0;
    target.row_end = std::min(h, v0 + kBandRows);
    raster_planes(scene, target, kernel);
    for (int id = 0; id < scene.size(); ++id) raster_object(scene, id, target, kernel);
    measurer.rows_ready(target.row_end);
  }
  info.pixels_dropped = measurer.dropped();
  info.pixels_hit = measurer.hits();
  return Status::Ok;
}

}  // namespace dodge::sim
