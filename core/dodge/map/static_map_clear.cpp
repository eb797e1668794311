// StaticMap's steps 1 and 2, forget and clear (static_map.hpp): cells not seen for keep_time_s
// are dropped, and a cell's slabs that this frame's pixels show free space beyond.
#include <algorithm>
#include <cmath>

#include "dodge/map/column_pass.hpp"
#include "dodge/map/static_map.hpp"

namespace dodge {

std::uint16_t StaticMap::slabs_seen_through(const StaticCell& cell, const DepthImageView& frame,
                                            const CameraIntrinsics& k, const UDepthMap& u_map,
                                            const DepthBins& bins, const PoseEstimate& pose,
                                            const Mat3& r_bw) const {
  const double s = params_.cell_size_m;
  // Through the middle of what the cell saw occupied, not of its square: the square's centre
  // of a jamb's edge cell lies in the door half the time the pose noise has its way.
  const double x_w = 0.5 * (cell.x_lo_m + cell.x_hi_m), y_w = 0.5 * (cell.y_lo_m + cell.y_hi_m);
  const Vec3 mid_b = r_bw * (Vec3(x_w, y_w, 0.5 * (cell.z_min_m + cell.z_max_m)) - pose.p_w);
  if (mid_b.x() < bins.lower_m(0)) return 0;  // behind or nearer than the camera sees
  // Beyond the cell's far side (its half diagonal beyond the middle) by clear_margin_m.
  const double far_side_m = mid_b.x() + 0.5 * std::sqrt(2.0) * s + params_.clear_margin_m;
  std::uint16_t blocked = 0;
  std::uint16_t through = slabs_seen_through_at(cell, x_w, y_w, far_side_m, frame, k, u_map, pose,
                                                r_bw, &blocked);
  if (through == 0) return 0;
  // Not the slabs that the columns through the two corners of the occupied part at its
  // extreme bearings show something at or before: the pose's error now against the one the
  // cell was mapped with moves a jamb's edge cell's middle into the door's columns, its whole
  // width rarely.
  const Vec3 corners[4] = {Vec3(cell.x_lo_m, cell.y_lo_m, 0.0), Vec3(cell.x_lo_m, cell.y_hi_m, 0.0),
                           Vec3(cell.x_hi_m, cell.y_lo_m, 0.0), Vec3(cell.x_hi_m, cell.y_hi_m, 0.0)};
  int first = 0, last = 0;  // the corners of the largest and smallest bearing (y_B / x_B)
  double first_tan = -INFINITY, last_tan = INFINITY;
  for (int i = 0; i < 4; ++i) {
    const Vec3 b = r_bw * (corners[i] + Vec3(0.0, 0.0, pose.p_w.z()) - pose.p_w);
    if (!(b.x() > 0.0)) return through;  // the cell straddles the camera's plane: the middle
    const double t = b.y() / b.x();
    if (t > first_tan) first_tan = t, first = i;
    if (t < last_tan) last_tan = t, last = i;
  }
  for (int i : {first, last}) {
    slabs_seen_through_at(cell, corners[i].x(), corners[i].y(), far_side_m, frame, k, u_map, pose,
                          r_bw, &blocked);
    through = static_cast<std::uint16_t>(through & ~blocked);
    if (through == 0) return 0;
  }
  return through;
}

std::uint16_t StaticMap::slabs_seen_through_at(const StaticCell& cell, double x_w, double y_w,
                                               double far_side_m, const DepthImageView& frame,
                                               const CameraIntrinsics& k, const UDepthMap& u_map,
                                               const PoseEstimate& pose, const Mat3& r_bw,
                                               std::uint16_t* blocked) const {
  *blocked = 0;
  const Vec3 mid_b = r_bw * (Vec3(x_w, y_w, 0.5 * (cell.z_min_m + cell.z_max_m)) - pose.p_w);
  if (!(mid_b.x() > 0.0)) return 0;
  const double u = k.cx - k.fx * mid_b.y() / mid_b.x();
  const long u_px = std::lround(u);
  if (!(u_px >= 0 && u_px < frame.width)) return 0;  // outside the image's columns
  const int col = static_cast<int>(u_px) / u_map.column_group();
  // The cell's rows of this column: its top and bottom through the camera.
  const Vec3 top_b = r_bw * (Vec3(x_w, y_w, cell.z_max_m) - pose.p_w);
  const Vec3 bottom_b = r_bw * (Vec3(x_w, y_w, cell.z_min_m) - pose.p_w);
  if (top_b.x() <= 0.0 || bottom_b.x() <= 0.0) return 0;
  const double v_top = k.cy - k.fy * top_b.z() / top_b.x();
  const double v_bottom = k.cy - k.fy * bottom_b.z() / bottom_b.x();
  const double v_lo = std::fmin(v_top, v_bottom), v_hi = std::fmax(v_top, v_bottom);
  if (!(v_hi >= -0.5 && v_lo <= frame.height - 0.5)) return 0;  // above or below the view
  const int row_first = std::max(0, static_cast<int>(std::lround(v_lo)));
  const int row_last = std::min(frame.height - 1, static_cast<int>(std::lround(v_hi)));
  // Seen through, slab by slab at its own heights: in a slab's rows of the column, pixels with
  // data beyond far_side_m, also beyond the detector's range (they still prove the ray free), and fewer than
  // min_return_pixels obstacle pixels (ones the U-map counted: in range, not ground) at or
  // before it. No data is not free space. Per slab, so a lintel above a door does not keep the
  // door's cells from being cleared.
  const double limit_mm = far_side_m * 1000.0;
  // A depth in mm d > limit_mm exactly when d > floor(limit_mm) (d an integer <= 65535).
  const int limit_floor_mm =
      static_cast<int>(std::floor(std::fmax(-1.0, std::fmin(limit_mm, 65535.0))));
  const int u_first = u_map.first_u(col), u_last = u_map.last_u(col);
  const int no_bin = u_map.bins();
  int beyond[kStaticMapSlabs] = {}, nearer[kStaticMapSlabs] = {};
  int beyond_all = 0, nearer_all = 0;
  // A row's height at the cell: linear in the row between the cell's top and bottom.
  const double dz_dv = v_hi > v_lo ? (cell.z_min_m - cell.z_max_m) / (v_bottom - v_top) : 0.0;
  // Heights within [z_min, z_max): the slabs slab_mask gave the cell's extent.
  const double z_below_top = std::nextafter(cell.z_max_m, cell.z_min_m);
  auto slab_at = [&](int v) {
    const double z_m = cell.z_max_m + (v - v_top) * dz_dv;
    return slab_of(std::fmax(cell.z_min_m, std::fmin(z_m, z_below_top)));
  };
  // Run by run of rows in one slab (column_pass.hpp), the pixels counted without a branch.
  auto count = [&](auto width_constant) {
    constexpr int kWidth = decltype(width_constant)::value;
    const int width = kWidth > 0 ? kWidth : u_last - u_first + 1;
    for (int v = row_first; v <= row_last;) {
      const int slab = slab_at(v);
      const int end = map_detail::slab_run_end(v, slab, cell.z_max_m - v_top * dz_dv, dz_dv,
                                               row_last, params_.slab_floor_m,
                                               params_.slab_height_m, slab_at);
      // Only the slabs the cell occupies: the rows above a table or below a lintel see the
      // room beyond and judge nothing of the cell (half the pixels the probes read were there).
      if (!(cell.slabs & (1u << slab))) {
        v = end + 1;
        continue;
      }
      int run_beyond = 0, run_nearer = 0;
      for (; v <= end; ++v) {
        const std::uint16_t* row = frame.data + static_cast<long>(v) * frame.stride + u_first;
        const std::uint8_t* row_bins = u_map.pixel_bins_row(v) + u_first;
        for (int j = 0; j < width; ++j) {
          const int d = row[j];
          const bool data = d != 0, far = d > limit_floor_mm;
          run_beyond += data & far;
          run_nearer += data & !far & (row_bins[j] < no_bin);
        }
      }
      beyond[slab] += run_beyond;
      nearer[slab] += run_nearer;
      beyond_all += run_beyond;
      nearer_all += run_nearer;
    }
  };
  map_detail::with_column_width(u_last - u_first + 1, count);
  std::uint16_t through = 0;
  for (int slab = 0; slab < kStaticMapSlabs; ++slab) {
    if (nearer[slab] >= params_.min_return_pixels)
      *blocked = static_cast<std::uint16_t>(*blocked | (1u << slab));
    else if (beyond[slab] >= params_.min_return_pixels)
      through = static_cast<std::uint16_t>(through | (1u << slab));
  }
  // Nothing at or before the cell in any of its occupied slabs' rows, and free space beyond:
  // all of it, also the slabs the view does not judge (the floor just behind them, or above or
  // below the image) when its rows are all in the image or the slabs seen through are at least
  // half of its slabs. The door's rows under a lintel seen from close by are not the lintel's.
  const bool rows_in_image = v_lo >= -0.5 && v_hi <= frame.height - 0.5;
  const bool most_seen = 2 * __builtin_popcount(static_cast<unsigned>(through & cell.slabs)) >=
                         __builtin_popcount(static_cast<unsigned>(cell.slabs));
  if ((rows_in_image || most_seen) && nearer_all < params_.min_return_pixels &&
      beyond_all >= params_.min_return_pixels)
    return cell.slabs;
  return through;
}

void StaticMap::forget_and_clear(const DepthImageView& frame, const CameraIntrinsics& k,
                                 const UDepthMap& u_map, const DepthBins& bins,
                                 const PoseEstimate& pose) {
  const Mat3 r_bw = pose.q_wb.toRotationMatrix().transpose();
  for (StaticCell& cell : cells_) {
    if (!cell.occupied) continue;
    if (t_s_ - cell.last_seen_t_s > params_.keep_time_s) {
      cell = StaticCell{};
      ++info_.num_forgotten;
      continue;
    }
    const std::uint16_t through = slabs_seen_through(cell, frame, k, u_map, bins, pose, r_bw);
    cell.slabs = static_cast<std::uint16_t>(cell.slabs & ~through);
    if (cell.slabs == 0) {
      cell = StaticCell{};
      ++info_.num_cleared;
    } else if (in_view(cell, frame, k, bins, pose, r_bw)) {
      ++cell.views;
    }
  }
}

bool StaticMap::in_view(const StaticCell& cell, const DepthImageView& frame,
                        const CameraIntrinsics& k, const DepthBins& bins,
                        const PoseEstimate& pose, const Mat3& r_bw) const {
  const Vec3 mid_w(0.5 * (cell.x_lo_m + cell.x_hi_m), 0.5 * (cell.y_lo_m + cell.y_hi_m),
                   0.5 * (cell.z_min_m + cell.z_max_m));
  const Vec3 mid_b = r_bw * (mid_w - pose.p_w);
  if (!(mid_b.x() >= bins.lower_m(0) && mid_b.x() < bins.upper_m(bins.count() - 1))) return false;
  const double u = k.cx - k.fx * mid_b.y() / mid_b.x();
  const double v = k.cy - k.fy * mid_b.z() / mid_b.x();
  return u >= 0.0 && u <= frame.width - 1.0 && v >= 0.0 && v <= frame.height - 1.0;
}

}  // namespace dodge
