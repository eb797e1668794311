// StaticMap's step 3, insert (static_map.hpp): structure points from the U-map's surface cells of
// each structure detection, with their height slabs from the column's pixels, and the
// footprints of settled static tracks.
#include <algorithm>
#include <cmath>

#include "dodge/detect/detector_params.hpp"
#include "dodge/map/column_pass.hpp"
#include "dodge/map/static_map.hpp"
#include "dodge/map/surface_bins.hpp"

namespace dodge {

namespace {
// Rows at the image's top and bottom: a surface with pixels there leaves the view.
constexpr int kImageEdgeRows = 3;
// Footprint cells per side rasterised for one track at most: a static track is smaller than
// a structure (2 m), so this only bounds the work for a diverged size estimate.
constexpr int kMaxTrackFootprintCells = 32;
}  // namespace

void StaticMap::insert_structures(const CameraIntrinsics& k, int image_height,
                                  const UDepthMap& u_map,
                                  const DepthBins& bins, const DetectionList& detections,
                                  const PoseEstimate& pose) {
  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  const int group = u_map.column_group();
  for (const Detection& d : detections) {
    if (!d.structure && !d.on_mapped_structure) continue;
    const bool refresh_only = !d.structure;
    const double half_h = 0.5 * std::fabs(d.size_w.z());
    const double z_lo = d.p_w.z() - half_h, z_hi = d.p_w.z() + half_h;
    const int col_first = std::max(0, d.u_left / group);
    const int col_last = std::min(u_map.columns() - 1, d.u_right / group);
    for (int c = col_first; c <= col_last; ++c) {
      const double u_centre = 0.5 * (u_map.first_u(c) + u_map.last_u(c));
      std::uint8_t surface[kMaxDepthBins];
      if (map_detail::surface_bins(u_map, bins, c, d.d_top_m, d.d_bottom_m, surface) == 0)
        continue;
      // The column's pixels are counted for these bins only: no other bin's counts are read.
      int wanted[kMaxDepthBins];
      int n_wanted = 0;
      for (int b = 0; b < u_map.bins(); ++b)
        if (surface[b]) wanted[n_wanted++] = b;
      column_bin_slabs(u_map, bins, k, pose, c, image_height, wanted, n_wanted);
      for (int b = 0; b < u_map.bins(); ++b) {
        if (!surface[b]) continue;
        // A run of adjacent surface bins in one column: a vertical surface seen through the depth
        // noise (one point at the run's count-weighted depth, so the noise does not thicken a
        // wall toward the MAV), or, wider than surface_run_m, an object with depth (a table
        // top): each bin a point.
        int last = b;
        while (last + 1 < u_map.bins() && surface[last + 1]) ++last;
        const bool one_surface = bins.upper_m(last) - bins.lower_m(b) <= params_.surface_run_m;
        for (int first = b; first <= last; first = one_surface ? last + 1 : first + 1) {
          const int end = one_surface ? last : first;
          // The pixels' mean position: depth, and height in B (a pitched camera sees a
          // vertical wall's rows at different depths and heights; with the detection's centre
          // height for all of them the wall's points would smear toward and away from the MAV).
          double weight = 0.0, weighted_depth = 0.0, z_b_sum = 0.0;
          int slab_pixels[kStaticMapSlabs] = {};
          int top_pixels = 0, bottom_pixels = 0;
          for (int bb = first; bb <= end; ++bb) {
            top_pixels += bin_top_pixels_[bb];
            bottom_pixels += bin_bottom_pixels_[bb];
            const double n = bin_pixels_[bb];
            weight += n;
            weighted_depth += n * bins.center_m(bb);
            z_b_sum += bin_z_b_sum_m_[bb];
            for (int sl = 0; sl < kStaticMapSlabs; ++sl) slab_pixels[sl] += bin_slab_pixels_[bb][sl];
          }
          const double depth_m = weight > 0.0 ? weighted_depth / weight : bins.center_m(first);
          const double z_b = weight > 0.0 ? z_b_sum / weight : d.p_b.z();
          const bool past_top = top_pixels >= params_.min_slab_pixels;
          const bool past_bottom = bottom_pixels >= params_.min_slab_pixels;
          insert_structure_point(k, pose, r_wb, u_centre, depth_m, z_b, z_lo, z_hi, slab_pixels,
                                 past_top, past_bottom, refresh_only);
        }
        b = last;
      }
    }
  }
}

void StaticMap::insert_structure_point(const CameraIntrinsics& k, const PoseEstimate& pose,
                                       const Mat3& r_wb, double u_centre, double depth_m,
                                       double z_b, double z_lo, double z_hi,
                                       const int* slab_pixels, bool past_top,
                                       bool past_bottom, bool refresh_only) {
  // z_B the pixels' mean height in B (it moves x, y through roll and pitch).
  const Vec3 p_w = map_detail::column_point_w(k, pose, r_wb, u_centre, depth_m, z_b);
  // The cell's own heights: the slabs the column's pixels at this depth fell in, so a lintel
  // over a door or a shelf's top does not close the space below it. The detection's box where
  // no slab has enough pixels.
  std::uint16_t slabs = 0;
  int lo = kStaticMapSlabs, hi = -1;
  for (int s = 0; s < kStaticMapSlabs; ++s)
    if (slab_pixels[s] >= params_.min_slab_pixels) {
      slabs = static_cast<std::uint16_t>(slabs | (1u << s));
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  // A surface that leaves the image at its top (bottom) row goes on where the camera cannot
  // see: up to the last slab (down to the first), or a wall seen from close by would look low
  // enough to climb over.
  if (hi >= 0 && past_top) {
    for (int s = hi; s < kStaticMapSlabs; ++s) slabs = static_cast<std::uint16_t>(slabs | (1u << s));
    hi = kStaticMapSlabs - 1;
  }
  if (hi >= 0 && past_bottom) {
    for (int s = 0; s <= lo; ++s) slabs = static_cast<std::uint16_t>(slabs | (1u << s));
    lo = 0;
  }
  double cell_lo = z_lo, cell_hi = z_hi;
  if (slabs == 0) {
    slabs = slab_mask(z_lo, z_hi);
  } else {
    // The slabs' own extent: a structure's box height is no better than its slabs.
    const double h = params_.slab_height_m, floor_m = params_.slab_floor_m;
    cell_lo = floor_m + lo * h;
    cell_hi = floor_m + (hi + 1) * h;
  }
  // The point stands for point_extent_m along its ray (the depth's uncertainty), not across
  // it: a jamb's edge is where its pixels end, to a pixel.
  const double ray_x = p_w.x() - pose.p_w.x(), ray_y = p_w.y() - pose.p_w.y();
  const double ray_len = std::hypot(ray_x, ray_y);
  const double along = ray_len > 0.0 ? params_.point_extent_m / ray_len : 0.0;
  if (refresh_only) {
    // A piece of the mapped structure keeps the cells it lies on, and makes none: a person who
    // stood by a wall, mapped with it, would otherwise paint the wall after them.
    const double s = params_.cell_size_m;
    const auto ix = static_cast<std::int32_t>(std::floor(p_w.x() / s));
    const auto iy = static_cast<std::int32_t>(std::floor(p_w.y() / s));
    const StaticCell& cell = cells_[slot_of(ix, iy)];
    if (!(cell.occupied && cell.ix == ix && cell.iy == iy)) return;
  }
  observe(p_w.x(), p_w.y(), along * std::fabs(ray_x), along * std::fabs(ray_y), cell_lo, cell_hi,
          slabs, false, pose);
  ++info_.num_structure_points;
}

void StaticMap::column_bin_slabs(const UDepthMap& u_map, const DepthBins& bins,
                                 const CameraIntrinsics& k, const PoseEstimate& pose, int col,
                                 int image_height, const int* wanted, int n_wanted) {
  // z_W of a pixel at row v and depth d: p_z + R_20 d + R_21 y_B + R_22 z_B with
  // z_B = -(v - cy) d / fy (eq. 3), y_B at the column's centre. Per bin, everything but the
  // R_22 z_B term is one constant (the same sums in the same order as for each pixel).
  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  const int u_first = u_map.first_u(col), u_last = u_map.last_u(col);
  const double u_centre = 0.5 * (u_first + u_last);
  const double r22 = r_wb(2, 2);
  auto z_b_at = [&](int v, double d) { return -(v - k.cy) * d / k.fy; };
  int remaining = 0;  // the wanted bins' pixels of this column not met yet
  for (int i = 0; i < n_wanted; ++i) {
    const int b = wanted[i];
    for (int s = 0; s < kStaticMapSlabs; ++s) bin_slab_pixels_[b][s] = 0;
    bin_pixels_[b] = u_map.count(col, b);  // the U-map counted the column's pixels per bin
    bin_row_sum_[b] = 0;
    bin_top_pixels_[b] = 0;
    bin_bottom_pixels_[b] = 0;
    const double d = bins.center_m(b);
    const double y_b = -(u_centre - k.cx) * d / k.fx;
    bin_depth_m_[b] = d;
    bin_z_w_base_m_[b] = pose.p_w.z() + r_wb(2, 0) * d + r_wb(2, 1) * y_b;
    bin_run_end_[b] = -1;
    bin_run_pixels_[b] = 0;
    bin_wanted_[b] = 1;
    remaining += bin_pixels_[b];
  }
  // A bin's slab changes only at a slab boundary of its line z_W(v) (column_pass.hpp); its
  // pixels are counted per run and added to the run's slab when the run ends.
  auto end_run = [&](int b) {
    std::uint16_t& n = bin_slab_pixels_[b][bin_run_slab_[b]];
    n = static_cast<std::uint16_t>(std::min<std::uint32_t>(0xffff, n + bin_run_pixels_[b]));
    bin_run_pixels_[b] = 0;
  };
  auto start_run = [&](int b, int v) {
    const double d = bin_depth_m_[b], base = bin_z_w_base_m_[b];
    const int slab = slab_of(base + r22 * z_b_at(v, d));
    const double dz_dv = -r22 * d / k.fy;
    bin_run_slab_[b] = slab;
    bin_run_end_[b] = map_detail::slab_run_end(
        v, slab, base - dz_dv * k.cy, dz_dv, image_height - 1, params_.slab_floor_m,
        params_.slab_height_m, [&](int row) { return slab_of(base + r22 * z_b_at(row, d)); });
  };
  // Rows after the wanted bins' last pixel add nothing; a row of none of them costs its loads
  // and one test. In the others every pixel takes the same steps, without a branch on its bin
  // (depth noise makes those unpredictable): the bins not wanted accumulate into their own
  // entries, never read (their run never starts: bin_run_end_ is kNoRun). A bin's z_B sum is
  // d / fy (n cy - sum of rows) by eq. 3: one integer add per pixel.
  auto scan = [&](auto width_constant) {
    constexpr int kWidth = decltype(width_constant)::value;
    const int width = kWidth > 0 ? kWidth : u_last - u_first + 1;
    const int stride = u_map.pixel_bins_stride();
    const std::uint8_t* px = u_map.pixel_bins_row(0) + u_first;
    for (int v = 0; v < image_height && remaining > 0; ++v, px += stride) {
      int counted = 0;  // the row's pixels of wanted bins
      for (int j = 0; j < width; ++j) counted += bin_wanted_[px[j]];
      if (counted == 0) continue;
      remaining -= counted;
      for (int j = 0; j < width; ++j) {
        const int b = px[j];
        if (v > bin_run_end_[b]) {
          if (bin_run_pixels_[b] > 0) end_run(b);
          start_run(b, v);
        }
        bin_row_sum_[b] += static_cast<std::uint32_t>(v);
        ++bin_run_pixels_[b];
      }
    }
  };
  map_detail::with_column_width(u_last - u_first + 1, scan);
  // The image's top and bottom rows (overlapping in an image of fewer than 2 x their rows).
  auto count_edge_rows = [&](int v_first, int v_end, int* per_bin) {
    for (int v = std::max(0, v_first); v < std::min(image_height, v_end); ++v) {
      const std::uint8_t* row = u_map.pixel_bins_row(v);
      for (int u = u_first; u <= u_last; ++u)
        if (bin_wanted_[row[u]]) ++per_bin[row[u]];
    }
  };
  count_edge_rows(0, kImageEdgeRows, bin_top_pixels_);
  count_edge_rows(image_height - kImageEdgeRows, image_height, bin_bottom_pixels_);
  for (int i = 0; i < n_wanted; ++i) {
    const int b = wanted[i];
    if (bin_run_pixels_[b] > 0) end_run(b);
    bin_z_b_sum_m_[b] = (bin_pixels_[b] * k.cy - static_cast<double>(bin_row_sum_[b])) *
                        bin_depth_m_[b] / k.fy;
    bin_run_end_[b] = kNoRun;
    bin_wanted_[b] = 0;
  }
}

void StaticMap::insert_static_tracks(const TrackList& tracks, const PoseEstimate& pose) {
  const double s = params_.cell_size_m;
  for (const Track& t : tracks) {
    // Matched this frame (not coasting on a prediction) and settled.
    if (t.status != TrackStatus::Confirmed || !settled_static(t, params_.track_min_static_age_s))
      continue;
    const Vec3 p = t.p_w(), size = t.size().cwiseAbs();
    const double half_l = 0.5 * size.x(), half_w = 0.5 * size.y(), half_h = 0.5 * size.z();
    const double c = std::cos(t.yaw_w), sn = std::sin(t.yaw_w);
    // The yawed footprint's bounding square, in cells, bounded against a diverged size.
    const double reach_x = std::fabs(c) * half_l + std::fabs(sn) * half_w;
    const double reach_y = std::fabs(sn) * half_l + std::fabs(c) * half_w;
    const auto ix0 = static_cast<std::int32_t>(std::floor((p.x() - reach_x) / s));
    const auto iy0 = static_cast<std::int32_t>(std::floor((p.y() - reach_y) / s));
    const int nx = std::min(kMaxTrackFootprintCells,
                            static_cast<int>(std::floor((p.x() + reach_x) / s) - ix0) + 1);
    const int ny = std::min(kMaxTrackFootprintCells,
                            static_cast<int>(std::floor((p.y() + reach_y) / s) - iy0) + 1);
    const std::uint16_t slabs = slab_mask(p.z() - half_h, p.z() + half_h);
    bool any = false;
    for (int jy = 0; jy < ny; ++jy)
      for (int jx = 0; jx < nx; ++jx) {
        const double x = (ix0 + jx + 0.5) * s, y = (iy0 + jy + 0.5) * s;
        // The cell's centre in the box's own axes (l along yaw_w).
        const double along = c * (x - p.x()) + sn * (y - p.y());
        const double across = -sn * (x - p.x()) + c * (y - p.y());
        if (std::fabs(along) > half_l || std::fabs(across) > half_w) continue;
        observe(x, y, 0.0, 0.0, p.z() - half_h, p.z() + half_h, slabs, true, pose);
        ++info_.num_track_cells;
        any = true;
      }
    // A footprint smaller than a cell still occupies the cell of its centre.
    if (!any) {
      observe(p.x(), p.y(), 0.0, 0.0, p.z() - half_h, p.z() + half_h, slabs, true, pose);
      ++info_.num_track_cells;
    }
  }
}

}  // namespace dodge
