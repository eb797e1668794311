#include "dodge/detect/ground_filter.hpp"

namespace dodge {

void GroundFilter::configure(const PoseEstimate& pose, const CameraIntrinsics& k, int width,
                             int height, const DetectorParams& params) {
  enabled_ = params.ground_removal;
  if (!enabled_) return;
  const Mat3 r = pose.q_wb.toRotationMatrix();
  for (int v = 0; v < height; ++v) row_term_[v] = r(2, 0) - r(2, 2) * (v - k.cy) / k.fy;
  for (int u = 0; u < width; ++u) column_term_[u] = -r(2, 1) * (u - k.cx) / k.fx;
  threshold_mm_ = 1000.0 * (params.ground_z_w + params.ground_clearance_m - pose.p_w.z());
}

}  // namespace dodge
