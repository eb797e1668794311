#pragma once
// A minimal synthetic depth camera for the pipeline tests: a level camera at the MAV's pose
// sees axis-aligned boxes (people) as rectangles of constant depth, everything else no data
// or, with a background, a far wall at that depth (a large room: what the known-free space,
// core/dodge/map/free_space.hpp, needs to let the MAV fly). Enough to exercise detector ->
// tracker -> MPC without the simulator's renderer.
#include <cmath>
#include <cstdint>
#include <vector>

#include "dodge/math/rotation.hpp"
#include "dodge/pipeline/pipeline.hpp"

namespace dodge::test {

struct BoxPerson {
  Vec3 centre_w;                       // box centre
  Vec3 size = Vec3(0.4, 0.5, 1.7);     // x (depth), y (width), z (height)
};

class SyntheticCamera {
 public:
  SyntheticCamera(const CameraIntrinsics& k, int width, int height)
      : k_(k), width_(width), height_(height), pixels_(static_cast<std::size_t>(width) * height) {}

  // Pixels no box covers read background_mm (0: no data).
  void set_background_mm(std::uint16_t background_mm) { background_mm_ = background_mm; }

  // Renders the boxes seen from the MAV at x (yaw only; roll and pitch ignored) at time t.
  DepthImageView render(const StateVector& x, const std::vector<BoxPerson>& people, double t) {
    std::fill(pixels_.begin(), pixels_.end(), std::uint16_t{0});
    const double c = std::cos(x[kPsi]), s = std::sin(x[kPsi]);
    for (const BoxPerson& b : people) {
      const Vec3 d = b.centre_w - x.segment<3>(kPx);
      const double depth = c * d.x() + s * d.y() - 0.5 * b.size.x();  // front face
      const double lateral = -s * d.x() + c * d.y();
      if (depth < 0.3) continue;
      const double y_hi = lateral + 0.5 * b.size.y(), y_lo = lateral - 0.5 * b.size.y();
      const double z_hi = d.z() + 0.5 * b.size.z(), z_lo = d.z() - 0.5 * b.size.z();
      const int u0 = clampi(static_cast<int>(std::floor(k_.cx - k_.fx * y_hi / depth)), width_);
      const int u1 = clampi(static_cast<int>(std::ceil(k_.cx - k_.fx * y_lo / depth)), width_);
      const int v0 = clampi(static_cast<int>(std::floor(k_.cy - k_.fy * z_hi / depth)), height_);
      const int v1 = clampi(static_cast<int>(std::ceil(k_.cy - k_.fy * z_lo / depth)), height_);
      const auto mm = static_cast<std::uint16_t>(std::lround(depth * 1000.0));
      for (int v = v0; v < v1; ++v)
        for (int u = u0; u < u1; ++u) {
          std::uint16_t& p = pixels_[static_cast<std::size_t>(v) * width_ + u];
          if (p == 0 || p > mm) p = mm;
        }
    }
    if (background_mm_ != 0)
      for (std::uint16_t& p : pixels_)
        if (p == 0) p = background_mm_;
    DepthImageView view;
    view.data = pixels_.data();
    view.width = width_;
    view.height = height_;
    view.stride = width_;
    view.t_s = t;
    return view;
  }

  static PoseEstimate pose(const StateVector& x, double t) {
    PoseEstimate p;
    p.t_s = t;
    p.p_w = x.segment<3>(kPx);
    p.q_wb = quaternion_from_euler(EulerZyx{0.0, 0.0, x[kPsi]});
    p.sigma_p_w = Mat3::Identity() * 1e-4;
    return p;
  }

 private:
  static int clampi(int v, int hi) { return v < 0 ? 0 : (v > hi ? hi : v); }
  CameraIntrinsics k_;
  int width_, height_;
  std::vector<std::uint16_t> pixels_;
  std::uint16_t background_mm_ = 0;
};

}  // namespace dodge::test
