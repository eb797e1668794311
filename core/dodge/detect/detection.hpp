#pragma once
// One obstacle found in one depth frame (paper §III-A, eqs. 2-4): the detector's output and
// the tracker's measurement. World-frame quantities follow eq. 4 with erratum 1.
#include "dodge/fixed_vector.hpp"
#include "dodge/types.hpp"

namespace dodge {

// Which sides of a box are not the obstacle's own edge: the image border (left, right, top,
// bottom) or the U-depth map's range limit (near, far) cut the obstacle there, so its extent
// along that axis is a lower bound and its centre is the visible part's. One record of the cut
// for every consumer (the tracker's measurement model: kalman.cpp bound_cut_sizes).
struct BoxCut {
  bool left = false, right = false;  // u_left / u_right within the border margin
  bool top = false, bottom = false;  // v_top / v_bottom within the border margin
  bool range_near = false, range_far = false;  // the region's first / last depth bin (near_m / far_m)
  bool image_border() const { return left || right || top || bottom; }  // size may be cut
  bool range_limit() const { return range_near || range_far; }
  bool any() const { return image_border() || range_limit(); }
};

struct Detection {
  double t_s = 0.0;            // frame time
  Vec3 p_w = Vec3::Zero();     // box centre in W (eq. 4)
  Vec3 size_w = Vec3::Zero();  // (l, w, h): thickness along the line of sight, width, height
  Mat3 sigma_p_w = Mat3::Identity();  // R Σ_B Rᵀ + Σ^W (erratum 1)
  Mat3 sigma_s = Mat3::Identity();    // size covariance, after the pitch/roll compensation
  double yaw_w = 0.0;          // yaw of the box in W: its l axis points along the camera's
                               // line of sight to the box centre ("facing the camera")
  Vec3 p_b = Vec3::Zero();     // centre in the body (camera) frame (eqs. 2, 3)
  Vec3 size_b = Vec3::Zero();  // (l, w, h) in the body frame

  // Where it was found: image box (pixels, inclusive) and U-map depth range (metres).
  int u_left = 0, u_right = 0, v_top = 0, v_bottom = 0;
  double d_top_m = 0.0, d_bottom_m = 0.0;
  int pixel_count = 0;

  BoxCut cut;              // which edges are cut
  bool structure = false;             // larger than a person-scale obstacle (a wall): not tracked
  // Set by the pipeline, not the detector: a piece of the static map's structure (cut to a
  // person's size by the image's side, StaticMap::mapped_structure_fraction): not tracked,
  // and in the map it only refreshes the cells it lies on.
  bool on_mapped_structure = false;
};

using DetectionList = FixedVector<Detection, kMaxDetections>;

}  // namespace dodge
