#pragma once
// The camera's field of view as five half-spaces n_j^T p <= m_j (eq. 16): the four side planes
// of the pyramid with its apex at the camera, and the depth-range plane, in W from the pose at
// planning time. The side planes are offset by FovParams::free_radius_m (the MAV's own ball
// around the camera is free space): a deviation from the paper's apex at the camera.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

struct FovHalfSpaces {
  Vec3 normal_w[kNumFovPlanes];   // outward unit normals n_j
  double offset[kNumFovPlanes];   // m_j
};

// r_wb rotates body (camera) vectors into W; p_w is the camera position (the apex).
FovHalfSpaces fov_half_spaces(const Vec3& p_w, const Mat3& r_wb, const FovParams& fov);

// min_j (m_j - n_j^T p): >= 0 inside the FOV.
double fov_margin(const FovHalfSpaces& fov, const Vec3& p_w);

}  // namespace dodge::plan
