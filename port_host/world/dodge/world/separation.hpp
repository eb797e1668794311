#pragma once
// The paper's separation measure: the distance from the MAV centre to an obstacle's surface.
// Exact (not a scaled-sphere approximation, which can under- or over-state the distance to an
// elongated ellipsoid and so hide a collision). Negative inside the obstacle: minus the
// distance to the surface from inside.
#include "dodge/types.hpp"

namespace dodge::world {

// Ellipsoid centred at `center` with semi-axes `semi_axes` along its own axes, rotated by
// `yaw_rad` about the world z axis.
double distance_to_ellipsoid(const Vec3& p_w, const Vec3& center, const Vec3& semi_axes,
                             double yaw_rad);

// Box centred at `center` with full edge lengths `size` (x, y, z in its own frame), rotated by
// `yaw_rad` about z.
double distance_to_box(const Vec3& p_w, const Vec3& center, const Vec3& size, double yaw_rad);

// Upright (z-axis) solid cylinder centred at `center` (mid-height) with `radius` and full
// `height`.
double distance_to_cylinder(const Vec3& p_w, const Vec3& center, double radius, double height);

}  // namespace dodge::world
