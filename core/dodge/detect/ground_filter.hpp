#pragma once
// Ground removal: with the pose, a pixel's world height is
//   z_W = p_z + d (R20 + R21 a_u + R22 b_v),  a_u = -(u - cx) / fx, b_v = -(v - cy) / fy,
// and pixels below ground_z_w + ground_clearance_m are the floor, not an obstacle. The floor
// never makes a point of interest by itself (eq. 1 is built for that), but its pixels beside
// and in front of a person's feet fall in the person's depth window and would stretch eq. 3's
// rows down and its depth span back (tests: "ground removal" shows 10-40 % size errors
// without it). The terms are precomputed per row and column, so a pixel costs a multiply-add.
#include "dodge/capacity.hpp"
#include "dodge/detect/detector_params.hpp"
#include "dodge/types.hpp"

namespace dodge {

class GroundFilter {
 public:
  void configure(const PoseEstimate& pose, const CameraIntrinsics& intrinsics, int width,
                 int height, const DetectorParams& params);
  bool enabled() const { return enabled_; }
  // The pixel (u, v) with depth d_mm > 0 is ground when
  // d_mm * (row_term(v) + column_terms()[u]) < threshold_mm() (UDepthMap::build tests it).
  double row_term(int v) const { return row_term_[v]; }
  const double* column_terms() const { return column_term_; }
  double threshold_mm() const { return threshold_mm_; }

 private:
  bool enabled_ = false;
  double threshold_mm_ = 0.0;  // (ground_z_w + clearance - p_z) in mm
  double row_term_[kMaxImageHeight]{};
  double column_term_[kMaxImageWidth]{};
};

}  // namespace dodge
