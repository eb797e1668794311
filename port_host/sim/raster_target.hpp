#pragma once
// What the rasterisers draw into: the exact depth (metres along the optical axis, as float,
// +inf where nothing is hit: 24 bits of mantissa, 0.6 um at 10 m, ample before the millimetres) and the id of the primitive each pixel shows (-1: none), row-major, with the
// per-pixel ray directions precomputed once per frame. Pixel (u, v) looks along
// d_c = (1, ray_a[u], ray_b[v]) in the camera frame, and along R_WB d_c in the world, so a hit
// at ray parameter t is at depth t.
#include <cstdint>

#include "dodge/types.hpp"

namespace dodge::sim {

struct RasterTarget {
  int width = 0;
  int height = 0;
  const double* ray_a = nullptr;  // per column: -(u - cx) / fx
  const double* ray_b = nullptr;  // per row: -(v - cy) / fy
  const float* ray_a_f = nullptr; // ray_a as float (the planes' per-pixel division)
  // The rows drawn: [row_begin, min(row_end, height)) (the renderer draws in bands of rows).
  int row_begin = 0;
  int row_end = 1 << 30;
  float* depth_m = nullptr;
  std::int16_t* label = nullptr;
  Mat3 r_wb = Mat3::Identity();   // camera -> world
  Vec3 p_w = Vec3::Zero();        // camera centre in the world
  CameraIntrinsics k;
};

// Hits nearer than this are the camera centre itself (as in the reference ray caster).
inline constexpr double kNearestHitM = 1e-6;

}  // namespace dodge::sim
