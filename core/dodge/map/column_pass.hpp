#pragma once
// Helpers of StaticMap's pixel passes over one U-map column's rows (column_bin_slabs,
// slabs_seen_through), and the point a column stands for.
//
// Runs of rows in one height slab. In both passes a row's height is a line in the row index v
// evaluated in floating point; every rounding step is monotone, so the slab of row v is
// monotone in v and the rows of one slab are a run. slab_run_end predicts where the run ends
// from the line and keeps the prediction only when the exact slab at its end agrees (a
// monotone sequence equal at both ends is constant between): the slabs are exactly the
// per-row formula's, with about two evaluations of it per run instead of one per row.
#include <type_traits>

#include "dodge/map/static_map_params.hpp"
#include "dodge/types.hpp"

namespace dodge::map_detail {

// A U-map column's point in W: its centre u_centre at depth_m and height z_b in B (eq. 3:
// y_B = -(u - cx) d / fx), through the pose's r_wb and position. What insertion maps and what
// mapped_structure_fraction looks up.
inline Vec3 column_point_w(const CameraIntrinsics& k, const PoseEstimate& pose, const Mat3& r_wb,
                           double u_centre, double depth_m, double z_b) {
  return pose.p_w + r_wb * Vec3(depth_m, -(u_centre - k.cx) * depth_m / k.fx, z_b);
}

// The last row e in [v, last_row] with rows v..e all in slab `slab` (the exact slab of row v),
// for heights z(row) ~ z0 + dz_dv row and slab k spanning [floor_m + k h, floor_m + (k + 1) h)
// (the first slab open below, the last open above). slab_at(row): the exact slab of a row.
// Where the line is no guide (the formula clamps the height, or the line is off), rows are
// probed at doubling distances, each probe checked: a few evaluations for any run.
template <class SlabAt>
int slab_run_end(int v, int slab, double z0, double dz_dv, int last_row, double floor_m,
                 double h, const SlabAt& slab_at) {
  if (v >= last_row) return v;
  // The row where the line leaves the slab, less one row of margin; the end of the rows when
  // it never does.
  double end = last_row;
  if (dz_dv < 0.0 && slab > 0)
    end = (floor_m + slab * h - z0) / dz_dv - 1.0;
  else if (dz_dv > 0.0 && slab < kStaticMapSlabs - 1)
    end = (floor_m + (slab + 1) * h - z0) / dz_dv - 1.0;
  if (end >= v + 1.0) {
    const int e = end < last_row ? static_cast<int>(end) : last_row;
    if (slab_at(e) == slab) return e;
  }
  int good = v;
  for (int step = 1; good < last_row; step *= 2) {
    const int probe = last_row - good > step ? good + step : last_row;
    if (slab_at(probe) != slab) break;
    good = probe;
  }
  return good;
}

// Calls pass(std::integral_constant<int, W>{}) with W = width when it is 1, 2, 4 or 8 (the
// column groups the detector allows: a row's pixels then unroll), else with W = 0 (the image's
// last, narrower column: the pass loops over its width).
template <class Pass>
void with_column_width(int width, const Pass& pass) {
  switch (width) {
    case 1: pass(std::integral_constant<int, 1>{}); break;
    case 2: pass(std::integral_constant<int, 2>{}); break;
    case 4: pass(std::integral_constant<int, 4>{}); break;
    case 8: pass(std::integral_constant<int, 8>{}); break;
    default: pass(std::integral_constant<int, 0>{}); break;
  }
}

}  // namespace dodge::map_detail
