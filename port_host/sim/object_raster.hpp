#pragma once
// Boxes, ellipsoids and cylinders rasterised over their screen bounds into a target the planes
// have been drawn into (a z-buffer: the nearer hit wins, the lower id on equal depth).
//
// Per object: the camera-to-object rotation M = to_local R_WB, so a pixel's direction in the
// object frame is M (1, a, b), three multiply-adds from its row's M (1, 0, b). The object's
// bounding box, projected, bounds its pixels. An ellipsoid's row is cut further to the columns
// where its ray equation has real roots: in the frame where it is the unit sphere the
// discriminant is a quadratic in a, solved once per row.
#include "sim/raster_target.hpp"
#include "sim/scene.hpp"
#include "sim/simd_kernel.hpp"

namespace dodge::sim {

// Draws primitive `id` (not a plane). `kernel`: simd_kernel.hpp (the ellipsoid rows built for
// AVX2 too: the same image).
void raster_object(const Scene& scene, int id, const RasterTarget& target,
                   SimdKernel kernel = SimdKernel::Auto);

}  // namespace dodge::sim
