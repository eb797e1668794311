#pragma once
// Body-frame position and size of one obstacle from its U-map region (eqs. 2 and 3).
//
// Eq. 2 as the paper writes it (x = d_b, l = 2 (d_b - d_t), y and w from the columns at depth
// d_b) assumes parallel projection, where an obstacle's silhouette lies at its centre's depth.
// Through a pinhole that is biased near the camera and off the optical axis (a 0.4 m-radius
// person at 1 m: 0.16 m short; at 3 m and 35 degrees bearing: the depths of its visible points
// span 2.06-2.64 m around a centre at 2.46 m). Measured instead in horizontal range
// rho = depth * sqrt(1 + ((u - cx) / fx)^2), the view of a round obstacle of half-thickness A
// at range rho is symmetric about its bearing: the front point is at rho - A and the two
// silhouette (tangent) points at sqrt(rho^2 - A^2). With rho_t and rho_b those two ranges,
//   rho = (rho_t^2 + rho_b^2) / (2 rho_t),  A = rho - rho_t = D + D^2 / (2 rho_t), D = rho_b - rho_t
// which tends to the paper's eq. 2 (A -> D) far away. A is capped at 2 D (a wall seen
// obliquely is no compact obstacle). The bearing beta and half-angle alpha of the columns give
//   x = rho cos(beta), y = rho sin(beta), l = 2 A, w = 2 rho sin(alpha)
// (w is the paper's (u_r - u_l) d_b / f on the axis).
#include <cstdint>

#include "dodge/detect/detector_params.hpp"
#include "dodge/detect/u_depth_map.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct RangeExtent {
  double front_m = 0.0;  // rho_t: front
  double back_m = 0.0;   // rho_b: the silhouette
};

// Quantiles of a histogram of horizontal ranges in kFineBinMm bins starting at first_mm,
// linearly interpolated within a bin. `total` is the sum of the histogram (> 0).
RangeExtent range_extent_from_histogram(const std::uint32_t* histogram, int bins, int first_mm,
                                        long total, double front_quantile,
                                        double back_quantile);

struct HorizontalBox {
  double range_m = 0.0;    // rho, horizontal range of the centre
  double bearing_rad = 0.0;  // beta, left positive
  double x_m = 0.0;  // depth of the centre
  double y_m = 0.0;
  double thickness_m = 0.0;  // l
  double width_m = 0.0;      // w
};

// Eq. 2 (with the perspective correction above) for image columns [u_left, u_right].
HorizontalBox horizontal_box(const RangeExtent& extent, int u_left, int u_right,
                             const CameraIntrinsics& intrinsics);

// sqrt(1 + ((u - cx) / fx)^2) for u in [0, width): depth to horizontal range, per column.
void column_range_scales(const CameraIntrinsics& intrinsics, int width, double* scales);

struct VerticalExtent {
  bool found = false;
  int v_top = 0, v_bottom = 0;  // inclusive rows
  int pixels = 0;               // pixels of the chosen rows inside the depth window
};

// Eq. 3's grouping: rows of the columns [u_left, u_right] with enough pixels whose horizontal
// range is in [range_lo_m, range_hi_m], among the pixels the U-map counted (not the ground);
// see DetectorParams, vertical extent. `scales` are the
// column_range_scales; window_mm (2 x image.width: lower bounds, then upper bounds) and
// row_counts (image.height) are scratch.
VerticalExtent vertical_extent(const DepthImageView& image, const UDepthMap& map, int u_left,
                               int u_right, double range_lo_m, double range_hi_m,
                               const double* scales, const DetectorParams& params,
                               std::uint16_t* window_mm, int* row_counts);

// Eq. 3 with the pixel convention of docs/design.md "Conventions" (erratum 5): z_B = -(v_c - cy) x / fy for the
// centre row v_c at the centre's depth x, h_B = (v_b - v_t + 1) d_b / fy at the silhouette's
// depth d_b.
void vertical_box(const VerticalExtent& rows, double x_m, double d_bottom_m,
                  const CameraIntrinsics& intrinsics, double& z_m, double& height_m);

}  // namespace dodge
