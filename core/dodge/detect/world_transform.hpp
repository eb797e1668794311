#pragma once
// Eq. 4 with erratum 1: a body-frame detection into the world frame.
//   p_W = R p_B + p^W,              Sigma_W = R Sigma_B R^T + Sigma^W
//   s_W = R_s s_B,                  Sigma_s,W = R_s Sigma_s,B R_s^T
// with R = R_WB of the pose and R_s = diag(cos theta, cos phi, 1 / (cos theta cos phi)), which
// undoes the pitch (theta) and roll (phi) that tilt an upright obstacle in the camera's view.
#include "dodge/detect/detection.hpp"
#include "dodge/types.hpp"

namespace dodge {

// Fills d.p_w, d.size_w, d.sigma_p_w, d.sigma_s and d.yaw_w from d.p_b, d.size_b and the two
// body-frame covariances. The pose is valid (unit quaternion).
void to_world(const Mat3& sigma_p_b, const Mat3& sigma_s_b, const PoseEstimate& pose,
              Detection& d);

}  // namespace dodge
