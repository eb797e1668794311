#pragma once
// Ray casting of one scene primitive. A ray is origin + t * dir with dir = R_WB (1, a, b): its x
// component in the camera frame is 1, so the hit parameter t *is* the depth along the optical
// axis that a depth camera reports. prepare() moves the per-frame work (the object's pose
// relative to the camera origin) out of the per-pixel loop.
#include <limits>

#include "sim/scene.hpp"

namespace dodge::sim {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

struct PreparedPrimitive {
  PrimitiveKind kind = PrimitiveKind::Plane;
  Mat3 to_local = Mat3::Identity();  // W -> object frame (Rz(-yaw))
  Vec3 origin_local = Vec3::Zero();  // ray origin in the object frame, relative to the centre
  Vec3 extents = Vec3::Zero();
  Vec3 inv_extents = Vec3::Zero();   // ellipsoid: 1 / semi-axes
  Vec3 normal = Vec3::UnitZ();       // plane
  double plane_offset = 0.0;         // plane: n . (point - origin)
  double bounding_radius = 0.0;      // box, ellipsoid, cylinder: a sphere about the centre
};

PreparedPrimitive prepare(const Primitive& primitive, const Vec3& ray_origin_w);

// The smallest t > t_min where the ray origin + t * dir_w meets the primitive, or kNoHit.
// One ray at a time: the tests' reference renderer; the renderer itself rasterises
// (plane_raster.hpp, object_raster.hpp).
double intersect(const PreparedPrimitive& p, const Vec3& dir_w, double t_min);

// The same for a box, ellipsoid or cylinder, with the direction already in the object frame
// (to_local * dir_w).
double intersect_in_object_frame(const PreparedPrimitive& p, const Vec3& dir_local, double t_min);

}  // namespace dodge::sim
