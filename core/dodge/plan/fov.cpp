#include "dodge/plan/fov.hpp"

#include <cmath>

namespace dodge::plan {

FovHalfSpaces fov_half_spaces(const Vec3& p_w, const Mat3& r_wb, const FovParams& fov) {
  const double sh = std::sin(fov.half_angle_horizontal_rad);
  const double ch = std::cos(fov.half_angle_horizontal_rad);
  const double sv = std::sin(fov.half_angle_vertical_rad);
  const double cv = std::cos(fov.half_angle_vertical_rad);
  // Body-frame normals: |y| <= x tan(h) and |z| <= x tan(v) as -x sin + |y| cos <= 0; x <= range.
  const Vec3 normals_b[kNumFovPlanes] = {Vec3(-sh, ch, 0.0), Vec3(-sh, -ch, 0.0),
                                         Vec3(-sv, 0.0, cv), Vec3(-sv, 0.0, -cv),
                                         Vec3(1.0, 0.0, 0.0)};
  FovHalfSpaces out;
  for (int j = 0; j < kNumFovPlanes; ++j) {
    out.normal_w[j] = r_wb * normals_b[j];
    out.offset[j] =
        out.normal_w[j].dot(p_w) + (j == kNumFovPlanes - 1 ? fov.range_m : fov.free_radius_m);
  }
  return out;
}

double fov_margin(const FovHalfSpaces& fov, const Vec3& p_w) {
  double margin = fov.offset[0] - fov.normal_w[0].dot(p_w);
  for (int j = 1; j < kNumFovPlanes; ++j)
    margin = std::fmin(margin, fov.offset[j] - fov.normal_w[j].dot(p_w));
  return margin;
}

}  // namespace dodge::plan
