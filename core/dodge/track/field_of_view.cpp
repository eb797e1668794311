#include "dodge/track/field_of_view.hpp"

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

}  // namespace dodge
