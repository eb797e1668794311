#pragma once
// The scene's planes (floor, ceiling, walls) rasterised row by row: the first pass of the
// renderer, writing every pixel of the target (nearest plane's depth and id, or +inf and -1).
//
// Along a pixel ray d = R_WB (1, a, b) a plane n.(x - c) = 0 is met at t = o / (n . d), with
// o = n.(c - p_w): the reciprocal depth w = 1/t = (n . d) / o is linear in (a, b), so within a
// row it is linear in the column. The nearest plane is the largest valid w. Over a block of
// columns one plane is nearest throughout when it is at both ends of the block with every
// other plane below it at both ends (a difference of linear functions keeps its sign between
// them): then each pixel costs one division, t = o / (n . d). Blocks where the nearest plane
// changes are resolved pixel by pixel.
#include "sim/raster_target.hpp"
#include "sim/scene.hpp"
#include "sim/simd_kernel.hpp"

namespace dodge::sim {

void raster_planes(const Scene& scene, const RasterTarget& target,
                   SimdKernel kernel = SimdKernel::Auto);

}  // namespace dodge::sim
