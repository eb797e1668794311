#include "sim/depth_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/validate.hpp"
#include "sim/ray_intersect.hpp"

namespace dodge::sim {
namespace {

constexpr double kMaxEncodableM = 65.535;  // uint16 millimetres
constexpr double kNearestHitM = 1e-6;      // ignore hits at the camera centre itself

struct PixelRect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive
};

// A conservative image rectangle for a bounding sphere (centre c_b in the camera frame,
// radius r): y/x and z/x are bounded over the sphere's axis-aligned box. A sphere reaching
// behind the image plane gets the whole image.
PixelRect screen_bounds(const Vec3& c_b, double r, const CameraIntrinsics& k, int w, int h) {
  PixelRect rect{0, w - 1, 0, h - 1};
  const double x_near = c_b.x() - r, x_far = c_b.x() + r;
  if (x_near <= 1e-3) return rect;
  auto ratio_max = [&](double a) { return a > 0.0 ? a / x_near : a / x_far; };
  auto ratio_min = [&](double a) { return a < 0.0 ? a / x_near : a / x_far; };
  // u = cx - fx * y/x, v = cy - fy * z/x: the largest y/x gives the smallest u.
  const double u_lo = k.cx - k.fx * ratio_max(c_b.y() + r);
  const double u_hi = k.cx - k.fx * ratio_min(c_b.y() - r);
  const double v_lo = k.cy - k.fy * ratio_max(c_b.z() + r);
  const double v_hi = k.cy - k.fy * ratio_min(c_b.z() - r);
  rect.u0 = std::max(0, static_cast<int>(std::floor(u_lo)) - 1);
  rect.u1 = std::min(w - 1, static_cast<int>(std::ceil(u_hi)) + 1);
  rect.v0 = std::max(0, static_cast<int>(std::floor(v_lo)) - 1);
  rect.v1 = std::min(h - 1, static_cast<int>(std::ceil(v_hi)) + 1);
  return rect;
}

bool valid_noise(const DepthNoise& n) {
  auto prob = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
  return std::isfinite(n.baseline_m) && n.baseline_m > 0.0 && std::isfinite(n.subpixel) &&
         n.subpixel >= 0.0 && prob(n.dropout_prob) && prob(n.edge_dropout_prob) &&
         n.edge_band_px >= 0 && std::isfinite(n.edge_jump_ratio) && n.edge_jump_ratio > 0.0 &&
         std::isfinite(n.min_range_m) && std::isfinite(n.max_range_m) &&
         n.min_range_m >= 0.0 && n.max_range_m > n.min_range_m;
}

bool is_depth_edge(double a, double b, double ratio) {
  if (std::isinf(a) != std::isinf(b)) return true;
  if (std::isinf(a)) return false;
  return std::abs(a - b) > ratio * std::min(a, b);
}

// Marks the band of `band` pixels on the far side of every horizontal and vertical depth
// edge, where a stereo pair has one imager occluded (and no depth).
void mark_edge_bands(const std::vector<double>& depth, int w, int h, const DepthNoise& noise,
                     std::vector<std::uint8_t>& band) {
  std::fill(band.begin(), band.end(), std::uint8_t{0});
  if (noise.edge_band_px == 0) return;
  auto at = [&](int u, int v) { return depth[static_cast<std::size_t>(v) * w + u]; };
  auto mark = [&](int u, int v) {
    if (u >= 0 && u < w && v >= 0 && v < h) band[static_cast<std::size_t>(v) * w + u] = 1;
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double d = at(u, v);
      if (u + 1 < w && is_depth_edge(d, at(u + 1, v), noise.edge_jump_ratio)) {
        const bool right_far = at(u + 1, v) > d;
        for (int k = 0; k < noise.edge_band_px; ++k) mark(right_far ? u + 1 + k : u - k, v);
      }
      if (v + 1 < h && is_depth_edge(d, at(u, v + 1), noise.edge_jump_ratio)) {
        const bool below_far = at(u, v + 1) > d;
        for (int k = 0; k < noise.edge_band_px; ++k) mark(u, below_far ? v + 1 + k : v - k);
      }
    }
  }
}

std::uint16_t to_mm(double z_m) {
  if (!(z_m > 0.0) || z_m > kMaxEncodableM) return 0;
  const long mm = std::lround(z_m * 1000.0);
  return static_cast<std::uint16_t>(std::clamp(mm, 1L, 65535L));
}

}  // namespace

void DepthImage::resize(int width, int height) {
  width_ = std::max(0, width);
  height_ = std::max(0, height);
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  depth_mm_.assign(n, 0);
  exact_m_.assign(n, kNoHit);
  label_.assign(n, -1);
  edge_band_.assign(n, 0);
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
              const DepthNoise& noise, std::mt19937_64& rng, DepthImage& out, RenderInfo& info) {
  const int w = out.width_, h = out.height_;
  if (w <= 0 || h <= 0 || !ok(validate(k)) || !ok(validate(pose)) || !valid_noise(noise))
    return Status::InvalidInput;
  if (scene.size() > 32767) return Status::InvalidInput;  // labels are int16

  info = RenderInfo{};
  const Mat3 r_wb = pose.q_wb.normalized().toRotationMatrix();
  const Vec3 axis_x = r_wb.col(0), axis_y = r_wb.col(1), axis_z = r_wb.col(2);
  std::fill(out.exact_m_.begin(), out.exact_m_.end(), kNoHit);
  std::fill(out.label_.begin(), out.label_.end(), std::int16_t{-1});

  // Z-buffer over primitives: each one only over the pixels its bounding sphere can cover.
  for (int id = 0; id < scene.size(); ++id) {
    const Primitive& primitive = scene.primitive(id);
    const PreparedPrimitive prepared = prepare(primitive, pose.p_w);
    PixelRect rect{0, w - 1, 0, h - 1};
    if (primitive.kind != PrimitiveKind::Plane) {
      const Vec3 c_b = r_wb.transpose() * (primitive.center - pose.p_w);
      rect = screen_bounds(c_b, prepared.bounding_radius, k, w, h);
    }
    for (int v = rect.v0; v <= rect.v1; ++v) {
      const Vec3 row_dir = axis_x - axis_z * ((v - k.cy) / k.fy);
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const Vec3 dir = row_dir - axis_y * ((u - k.cx) / k.fx);
        const double t = intersect(prepared, dir, kNearestHitM);
        const std::size_t i = out.index(u, v);
        if (t < out.exact_m_[i]) {
          out.exact_m_[i] = t;
          out.label_[i] = static_cast<std::int16_t>(id);
        }
      }
    }
  }

  if (noise.enabled) mark_edge_bands(out.exact_m_, w, h, noise, out.edge_band_);
  const double f = k.fx;
  for (std::size_t i = 0; i < out.exact_m_.size(); ++i) {
    const double z = out.exact_m_[i];
    if (std::isinf(z)) {
      out.depth_mm_[i] = 0;
      continue;
    }
    ++info.pixels_hit;
    if (!noise.enabled) {
      out.depth_mm_[i] = to_mm(z);
      continue;
    }
    bool dropped = z < noise.min_range_m || z > noise.max_range_m;
    if (!dropped && out.edge_band_[i] && uniform01(rng) < noise.edge_dropout_prob) dropped = true;
    if (!dropped && uniform01(rng) < noise.dropout_prob) dropped = true;
    if (dropped) {
      out.depth_mm_[i] = 0;
      ++info.pixels_dropped;
      continue;
    }
    out.depth_mm_[i] = to_mm(z + noise.sigma_m(z, f) * standard_normal(rng));
  }
  return Status::Ok;
}

}  // namespace dodge::sim
