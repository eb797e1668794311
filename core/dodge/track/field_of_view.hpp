#pragma once
// Is a world point where the camera should see it? The life cycle drops a track sooner when it
// is predicted inside the current view and range and still unmatched (issue 4).
#include "dodge/track/tracker_params.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct CameraView {
  Vec3 p_w = Vec3::Zero();
  Mat3 r_wb = Mat3::Identity();  // body (camera) to world
  CameraIntrinsics intrinsics;
  int width = 0;
  int height = 0;
};

CameraView make_camera_view(const PoseEstimate& pose, const CameraIntrinsics& intrinsics,
                            int width, int height);

// In front of the camera between fov_min_range_m and fov_max_range_m (along the optical
// axis) and projecting at least fov_margin_px inside the image (docs/design.md "Conventions", pixels:
// u = cx − fx y_B / x_B, v = cy − fy z_B / x_B).
bool in_field_of_view(const Vec3& p_w, const CameraView& view, const TrackerParams& params);

// The nearer box (centre near_w, half width near_half_width) hides the farther one: it is closer
// to the camera and covers at least half of the farther box's bearing interval.
bool occludes(const Vec3& near_w, double near_half_width, const Vec3& far_w, double far_half_width,
              const CameraView& view);

}  // namespace dodge
