#include "dodge/track/field_of_view.hpp"

#include <cmath>

namespace dodge {

CameraView make_camera_view(const PoseEstimate& pose, const CameraIntrinsics& intrinsics,
                            int width, int height) {
  CameraView view;
  view.p_w = pose.p_w;
  view.r_wb = pose.q_wb.normalized().toRotationMatrix();
  view.intrinsics = intrinsics;
  view.width = width;
  view.height = height;
  return view;
}

bool in_field_of_view(const Vec3& p_w, const CameraView& view, const TrackerParams& params) {
  const Vec3 p_b = view.r_wb.transpose() * (p_w - view.p_w);
  const double depth = p_b.x();
  if (!(depth >= params.fov_min_range_m && depth <= params.fov_max_range_m)) return false;
  const CameraIntrinsics& k = view.intrinsics;
  const double u = k.cx - k.fx * p_b.y() / depth;
  const double v = k.cy - k.fy * p_b.z() / depth;
  const double m = params.fov_margin_px;
  return u >= m && u <= view.width - 1 - m && v >= m && v <= view.height - 1 - m;
}

namespace {
// Bearing (rad, positive to the left) and range of a point in the camera's horizontal plane.
void bearing_range(const Vec3& p_w, const CameraView& view, double& bearing, double& range) {
  const Vec3 p_b = view.r_wb.transpose() * (p_w - view.p_w);
  bearing = std::atan2(p_b.y(), p_b.x());
  range = std::hypot(p_b.x(), p_b.y());
}
}  // namespace

bool occludes(const Vec3& near_w, double near_half_width, const Vec3& far_w, double far_half_width,
              const CameraView& view) {
  double b_near = 0.0, r_near = 0.0, b_far = 0.0, r_far = 0.0;
  bearing_range(near_w, view, b_near, r_near);
  bearing_range(far_w, view, b_far, r_far);
  if (!(r_near < r_far) || !(r_near > 0.0)) return false;
  const double h_near = std::atan2(near_half_width, r_near);
  const double h_far = std::atan2(far_half_width, r_far);
  const double overlap = std::fmin(b_near + h_near, b_far + h_far) -
                         std::fmax(b_near - h_near, b_far - h_far);
  return overlap >= h_far;  // at least half of the farther box's 2 h_far
}

}  // namespace dodge
