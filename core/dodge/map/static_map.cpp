#include "dodge/map/static_map.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/math/symmetric.hpp"
#include "dodge/validate.hpp"

namespace dodge {

namespace {
// Rows at the image's top and bottom: a surface with pixels there leaves the view.
constexpr int kImageEdgeRows = 3;

// A later point of the same frame widens that frame's extent [*frame_lo, *frame_hi] to
// [lo, hi]; the running means move by the widening times the frame's weight.
void widen_frame_extent(double lo, double hi, double* frame_lo, double* frame_hi, double weight,
                        double* mean_lo, double* mean_hi) {
  if (lo < *frame_lo) {
    *mean_lo += weight * (lo - *frame_lo);
    *frame_lo = lo;
  }
  if (hi > *frame_hi) {
    *mean_hi += weight * (hi - *frame_hi);
    *frame_hi = hi;
  }
}

// a mod n in [0, n) for any sign of a.
int positive_mod(std::int32_t a, int n) {
  const int r = static_cast<int>(a % n);
  return r < 0 ? r + n : r;
}

bool finite_detection(const Detection& d) {
  return all_finite(d.p_w) && all_finite(d.size_w) && all_finite(d.p_b) &&
         std::isfinite(d.d_top_m) && std::isfinite(d.d_bottom_m);
}

// Footprint cells per side rasterised for one track at most: a static track is smaller than
// a structure (2 m), so this only bounds the work for a diverged size estimate.
constexpr int kMaxTrackFootprintCells = 32;

// A candidate of boxes_near: its distance and what breaks ties.
struct Nearby {
  double distance_m = 0.0;
  std::int32_t ix = 0, iy = 0;
  int slot = 0;
};
bool nearer(const Nearby& a, const Nearby& b) {
  if (a.distance_m != b.distance_m) return a.distance_m < b.distance_m;
  if (a.ix != b.ix) return a.ix < b.ix;
  return a.iy < b.iy;
}

}  // namespace

StaticMap::StaticMap(const StaticMapParams& params)
    : params_(params), init_status_(validate(params)) {
  if (init_status_ == Status::Ok) side_ = params.window_side_cells;
}

void StaticMap::reset() {
  for (StaticCell& c : cells_) c = StaticCell{};
  info_ = StaticMapInfo{};
  has_time_ = false;
  t_s_ = 0.0;
  frame_ = 0;
}

int StaticMap::slot_of(std::int32_t ix, std::int32_t iy) const {
  return positive_mod(iy, side_) * side_ + positive_mod(ix, side_);
}

StaticBox StaticMap::box_of(const StaticCell& cell, int slot) const {
  const double s = params_.cell_size_m;
  StaticBox box;
  // The points' extent grown by point_extent_m (the depth bin a point stands for), within the
  // square.
  const double pad = params_.point_extent_m;
  box.min_w = Vec3(std::fmax(cell.ix * s, cell.x_lo_m - pad),
                   std::fmax(cell.iy * s, cell.y_lo_m - pad), cell.z_min_m);
  box.max_w = Vec3(std::fmin((cell.ix + 1) * s, cell.x_hi_m + pad),
                   std::fmin((cell.iy + 1) * s, cell.y_hi_m + pad), cell.z_max_m);
  box.id = slot;
  return box;
}

int StaticMap::slab_of(double z_m) const {
  const double k = std::floor((z_m - params_.slab_floor_m) / params_.slab_height_m);
  if (!(k > 0.0)) return 0;
  return k >= kStaticMapSlabs - 1 ? kStaticMapSlabs - 1 : static_cast<int>(k);
}

std::uint16_t StaticMap::slab_mask(double z_lo_m, double z_hi_m) const {
  // Half-open [lo, hi): a height on a slab's lower boundary does not reach into that slab.
  const double lo_m = std::fmin(z_lo_m, z_hi_m), hi_m = std::fmax(z_lo_m, z_hi_m);
  const int lo = slab_of(lo_m), hi = slab_of(hi_m > lo_m ? std::nextafter(hi_m, lo_m) : lo_m);
  std::uint16_t mask = 0;
  for (int k = lo; k <= hi; ++k) mask = static_cast<std::uint16_t>(mask | (1u << k));
  return mask;
}

int StaticMap::slab_boxes_of(const StaticCell& cell, int slot, StaticBox* out,
                             int max_boxes) const {
  int count = 0;
  const double h = params_.slab_height_m, floor_m = params_.slab_floor_m;
  for (int k = 0; k < kStaticMapSlabs && count < max_boxes;) {
    if (!(cell.slabs & (1u << k))) {
      ++k;
      continue;
    }
    int end = k;
    while (end + 1 < kStaticMapSlabs && (cell.slabs & (1u << (end + 1)))) ++end;
    StaticBox box = box_of(cell, slot);
    // The run's heights; the first and last slab reach as low / high as the cell was seen.
    const double run_lo = k == 0 ? cell.z_min_m : floor_m + k * h;
    const double run_hi = end == kStaticMapSlabs - 1 ? cell.z_max_m : floor_m + (end + 1) * h;
    box.min_w.z() = std::fmax(cell.z_min_m, run_lo);
    box.max_w.z() = std::fmin(cell.z_max_m, run_hi);
    if (box.max_w.z() < box.min_w.z()) box.max_w.z() = box.min_w.z();
    out[count++] = box;
    k = end + 1;
  }
  return count;
}

double StaticMap::centre_distance_m(std::int32_t ix, std::int32_t iy, const Vec3& p_w) const {
  const double s = params_.cell_size_m;
  return std::hypot((ix + 0.5) * s - p_w.x(), (iy + 0.5) * s - p_w.y());
}

Status StaticMap::validate_frame(const DepthImageView& frame, const CameraIntrinsics& k,
                                 const UDepthMap& u_map, const DepthBins& bins,
                                 const DetectionList& detections, const TrackList& tracks,
                                 const PoseEstimate& pose) const {
  if (init_status_ != Status::Ok) return Status::InvalidInput;
  if (validate(frame) != Status::Ok || validate(k) != Status::Ok ||
      validate(pose) != Status::Ok)
    return Status::InvalidInput;
  if (!(std::fabs(pose.p_w.x()) <= kMaxStaticMapCoordinateM &&
        std::fabs(pose.p_w.y()) <= kMaxStaticMapCoordinateM))
    return Status::InvalidInput;
  if (has_time_ && pose.t_s < t_s_) return Status::InvalidInput;
  // The U-map of this frame's size, over these bins.
  const int group = u_map.column_group();
  if (group < 1 || u_map.columns() != (frame.width + group - 1) / group ||
      u_map.columns() > kMaxUMapColumns || bins.count() < 1 || u_map.bins() != bins.count())
    return Status::InvalidInput;
  for (const Detection& d : detections)
    if (!finite_detection(d)) return Status::InvalidInput;
  for (const Track& t : tracks)
    if (!all_finite(t.x) || !std::isfinite(t.yaw_w)) return Status::InvalidInput;
  return Status::Ok;
}

Status StaticMap::update(const DepthImageView& frame, const CameraIntrinsics& intrinsics,
                         const UDepthMap& u_map, const DepthBins& bins,
                         const DetectionList& detections, const TrackList& tracks,
                         const PoseEstimate& pose) {
  if (validate_frame(frame, intrinsics, u_map, bins, detections, tracks, pose) != Status::Ok)
    return Status::InvalidInput;  // info_ too stays as it was
  if (has_time_ && pose.t_s == t_s_) {
    info_.repeated_timestamp = true;
    return info_.status = Status::Ok;
  }
  const long frames = info_.frames + 1;
  info_ = StaticMapInfo{};
  info_.frames = frames;
  info_.t_s = pose.t_s;
  has_time_ = true;
  t_s_ = pose.t_s;
  ++frame_;

  forget_and_clear(frame, intrinsics, u_map, bins, pose);
  insert_structures(intrinsics, frame.height, u_map, bins, detections, pose);
  insert_static_tracks(tracks, pose);

  for (int i = 0; i < slot_count(); ++i) {
    if (!cells_[i].occupied) continue;
    ++info_.num_cells;
    if (reported(cells_[i])) ++info_.num_reported;
  }
  return info_.status = info_.num_rejected > 0 ? Status::CapacityExceeded : Status::Ok;
}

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
  // data beyond the cell's far side (its half diagonal beyond the centre) by clear_margin_m,
  // also beyond the detector's range (they still prove the ray free), and fewer than
  // min_return_pixels obstacle pixels (ones the U-map counted: in range, not ground) at or
  // before it. No data is not free space. Per slab, so a lintel above a door does not keep the
  // door's cells from being cleared.
  const double far_side_m = mid_b.x() + 0.5 * std::sqrt(2.0) * s + params_.clear_margin_m;
  const double limit_mm = far_side_m * 1000.0;
  const int u_first = u_map.first_u(col), u_last = u_map.last_u(col);
  const int no_bin = u_map.bins();
  int beyond[kStaticMapSlabs] = {}, nearer[kStaticMapSlabs] = {};
  int beyond_all = 0, nearer_all = 0;
  // A row's height at the cell: linear in the row between the cell's top and bottom.
  const double dz_dv = v_hi > v_lo ? (cell.z_min_m - cell.z_max_m) / (v_bottom - v_top) : 0.0;
  for (int v = row_first; v <= row_last; ++v) {
    // Within [z_min, z_max): the slabs slab_mask gave the cell's extent.
    const double z_m = cell.z_max_m + (v - v_top) * dz_dv;
    const int slab = slab_of(std::fmax(cell.z_min_m, std::fmin(z_m, std::nextafter(cell.z_max_m, cell.z_min_m))));
    const std::uint16_t* row = frame.data + static_cast<long>(v) * frame.stride;
    const std::uint8_t* row_bins = u_map.pixel_bins_row(v);
    for (int uu = u_first; uu <= u_last; ++uu) {
      const std::uint16_t d = row[uu];
      if (d == 0) continue;
      if (d > limit_mm) {
        ++beyond[slab];
        ++beyond_all;
      } else if (row_bins[uu] < no_bin) {
        ++nearer[slab];
        ++nearer_all;
      }
    }
  }
  // Nothing at or before the cell in any of its rows, and free space beyond: all of it, also
  // the slabs the view does not judge (out of the image, or the floor just behind them).
  if (nearer_all < params_.min_return_pixels && beyond_all >= params_.min_return_pixels)
    return cell.slabs;
  std::uint16_t through = 0;
  for (int slab = 0; slab < kStaticMapSlabs; ++slab)
    if (beyond[slab] >= params_.min_return_pixels && nearer[slab] < params_.min_return_pixels)
      through = static_cast<std::uint16_t>(through | (1u << slab));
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

void StaticMap::observe(double x_w, double y_w, double z_lo_m, double z_hi_m,
                        std::uint16_t slabs, bool whole_square, const Vec3& mav_p_w) {
  const double s = params_.cell_size_m;
  const auto ix = static_cast<std::int32_t>(std::floor(x_w / s));
  const auto iy = static_cast<std::int32_t>(std::floor(y_w / s));
  StaticCell& cell = cells_[slot_of(ix, iy)];
  if (cell.occupied && (cell.ix != ix || cell.iy != iy)) {
    // Another cell aliases this slot: the one nearer the MAV keeps it.
    if (centre_distance_m(cell.ix, cell.iy, mav_p_w) <= centre_distance_m(ix, iy, mav_p_w)) {
      ++info_.num_rejected;
      return;
    }
    cell = StaticCell{};
    ++info_.num_evicted;
  }
  const bool first_of_frame = cell.last_hit_frame != frame_;
  if (!cell.occupied) {
    cell.occupied = true;
    cell.ix = ix;
    cell.iy = iy;
    cell.z_min_m = z_lo_m;
    cell.z_max_m = z_hi_m;
    cell.slabs = slabs;
    ++info_.num_new;
  } else {
    cell.z_min_m = std::fmin(cell.z_min_m, z_lo_m);
    cell.z_max_m = std::fmax(cell.z_max_m, z_hi_m);
    cell.slabs = static_cast<std::uint16_t>(cell.slabs | slabs);
  }
  // This observation's extent in the square: the point, or the whole square for a footprint.
  const double x_lo = whole_square ? ix * s : x_w, x_hi = whole_square ? (ix + 1) * s : x_w;
  const double y_lo = whole_square ? iy * s : y_w, y_hi = whole_square ? (iy + 1) * s : y_w;
  if (first_of_frame) {
    // A new frame's extent enters the running mean with weight 1 / min(frames, memory); later
    // points of the same frame move the mean by what they widen that frame's extent.
    const int frames = std::min(cell.hits + 1, params_.extent_memory_frames);
    cell.frame_weight = 1.0 / frames;
    cell.frame_x_lo_m = x_lo;
    cell.frame_x_hi_m = x_hi;
    cell.frame_y_lo_m = y_lo;
    cell.frame_y_hi_m = y_hi;
    if (cell.hits == 0) {
      cell.x_lo_m = x_lo;
      cell.x_hi_m = x_hi;
      cell.y_lo_m = y_lo;
      cell.y_hi_m = y_hi;
    } else {
      cell.x_lo_m += cell.frame_weight * (x_lo - cell.x_lo_m);
      cell.x_hi_m += cell.frame_weight * (x_hi - cell.x_hi_m);
      cell.y_lo_m += cell.frame_weight * (y_lo - cell.y_lo_m);
      cell.y_hi_m += cell.frame_weight * (y_hi - cell.y_hi_m);
    }
    cell.last_hit_frame = frame_;
    ++cell.hits;
  } else {
    widen_frame_extent(x_lo, x_hi, &cell.frame_x_lo_m, &cell.frame_x_hi_m, cell.frame_weight,
                       &cell.x_lo_m, &cell.x_hi_m);
    widen_frame_extent(y_lo, y_hi, &cell.frame_y_lo_m, &cell.frame_y_hi_m, cell.frame_weight,
                       &cell.y_lo_m, &cell.y_hi_m);
  }
  cell.last_seen_t_s = t_s_;
}

void StaticMap::insert_structures(const CameraIntrinsics& k, int image_height,
                                  const UDepthMap& u_map,
                                  const DepthBins& bins, const DetectionList& detections,
                                  const PoseEstimate& pose) {
  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  const int group = u_map.column_group();
  for (const Detection& d : detections) {
    if (!d.structure) continue;
    const double half_h = 0.5 * std::fabs(d.size_w.z());
    const double z_lo = d.p_w.z() - half_h, z_hi = d.p_w.z() + half_h;
    const int col_first = std::max(0, d.u_left / group);
    const int col_last = std::min(u_map.columns() - 1, d.u_right / group);
    for (int c = col_first; c <= col_last; ++c) {
      const double u_centre = 0.5 * (u_map.first_u(c) + u_map.last_u(c));
      bool slabs_counted = false;
      auto in_structure = [&](int b) {
        const double depth_m = bins.center_m(b);
        return depth_m >= d.d_top_m && depth_m <= d.d_bottom_m && u_map.is_poi(c, b);
      };
      for (int b = 0; b < u_map.bins(); ++b) {
        if (!in_structure(b)) continue;
        if (!slabs_counted) {
          column_bin_slabs(u_map, bins, k, pose, c, image_height);
          slabs_counted = true;
        }
        // A run of adjacent POI bins in one column: a vertical surface seen through the depth
        // noise (one point at the run's count-weighted depth, so the noise does not thicken a
        // wall toward the MAV), or, wider than surface_run_m, an object with depth (a table
        // top): each bin a point.
        int last = b;
        while (last + 1 < u_map.bins() && in_structure(last + 1)) ++last;
        const bool surface = bins.upper_m(last) - bins.lower_m(b) <= params_.surface_run_m;
        for (int first = b; first <= last; first = surface ? last + 1 : first + 1) {
          const int end = surface ? last : first;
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
                                 past_top, past_bottom);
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
                                       bool past_bottom) {
  // y_B = -(u - cx) d / fx; z_B the pixels' mean height in B (it moves x, y through roll and
  // pitch).
  const Vec3 p_b(depth_m, -(u_centre - k.cx) * depth_m / k.fx, z_b);
  const Vec3 p_w = pose.p_w + r_wb * p_b;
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
  observe(p_w.x(), p_w.y(), cell_lo, cell_hi, slabs, false, pose.p_w);
  ++info_.num_structure_points;
}

void StaticMap::column_bin_slabs(const UDepthMap& u_map, const DepthBins& bins,
                                 const CameraIntrinsics& k, const PoseEstimate& pose, int col,
                                 int image_height) {
  const int n_bins = u_map.bins();
  for (int b = 0; b < n_bins; ++b) {
    for (int s = 0; s < kStaticMapSlabs; ++s) bin_slab_pixels_[b][s] = 0;
    bin_pixels_[b] = 0;
    bin_z_b_sum_m_[b] = 0.0;
    bin_top_pixels_[b] = 0;
    bin_bottom_pixels_[b] = 0;
  }
  // z_W of a pixel at row v and depth d: p_z + R_20 d + R_21 y_B + R_22 z_B with
  // z_B = -(v - cy) d / fy (eq. 3), y_B at the column's centre.
  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  const int u_first = u_map.first_u(col), u_last = u_map.last_u(col);
  const double u_centre = 0.5 * (u_first + u_last);
  for (int v = 0; v < image_height; ++v) {
    const std::uint8_t* row = u_map.pixel_bins_row(v);
    for (int u = u_first; u <= u_last; ++u) {
      const int b = row[u];
      if (b >= n_bins) continue;
      const double d = bins.center_m(b);
      const double y_b = -(u_centre - k.cx) * d / k.fx, z_b = -(v - k.cy) * d / k.fy;
      const double z_w = pose.p_w.z() + r_wb(2, 0) * d + r_wb(2, 1) * y_b + r_wb(2, 2) * z_b;
      std::uint16_t& n = bin_slab_pixels_[b][slab_of(z_w)];
      if (n < 0xffff) ++n;
      ++bin_pixels_[b];
      bin_z_b_sum_m_[b] += z_b;
      if (v < kImageEdgeRows) ++bin_top_pixels_[b];
      if (v >= image_height - kImageEdgeRows) ++bin_bottom_pixels_[b];
    }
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
        observe(x, y, p.z() - half_h, p.z() + half_h, slabs, true, pose.p_w);
        ++info_.num_track_cells;
        any = true;
      }
    // A footprint smaller than a cell still occupies the cell of its centre.
    if (!any) {
      observe(p.x(), p.y(), p.z() - half_h, p.z() + half_h, slabs, true, pose.p_w);
      ++info_.num_track_cells;
    }
  }
}

Status StaticMap::boxes_near(const Vec3& p_w, double radius_m, StaticBoxList* out) const {
  if (out == nullptr || !all_finite(p_w) || !(std::isfinite(radius_m) && radius_m > 0.0))
    return Status::InvalidInput;
  // The kMaxStaticBoxes nearest as a max-heap on distance (the farthest kept one on top).
  Nearby heap[kMaxStaticBoxes];
  int kept = 0;
  bool overflow = false;
  const double s = params_.cell_size_m;
  for (int i = 0; i < slot_count(); ++i) {
    const StaticCell& cell = cells_[i];
    if (!reported(cell)) continue;
    // Horizontal distance from p_w to the cell's square.
    const double dx = std::fmax(0.0, std::fmax(cell.ix * s - p_w.x(), p_w.x() - (cell.ix + 1) * s));
    const double dy = std::fmax(0.0, std::fmax(cell.iy * s - p_w.y(), p_w.y() - (cell.iy + 1) * s));
    const Nearby n{std::hypot(dx, dy), cell.ix, cell.iy, i};
    if (n.distance_m > radius_m) continue;
    if (kept < kMaxStaticBoxes) {
      heap[kept++] = n;
      std::push_heap(heap, heap + kept, nearer);
    } else {
      overflow = true;
      if (nearer(n, heap[0])) {
        std::pop_heap(heap, heap + kept, nearer);
        heap[kept - 1] = n;
        std::push_heap(heap, heap + kept, nearer);
      }
    }
  }
  std::sort_heap(heap, heap + kept, nearer);
  // One box per run of occupied slabs, nearest cells first, while the list has room.
  out->clear();
  StaticBox runs[kStaticMapSlabs];
  for (int j = 0; j < kept; ++j) {
    const int n = slab_boxes_of(cells_[heap[j].slot], heap[j].slot, runs, kStaticMapSlabs);
    for (int r = 0; r < n; ++r)
      if (!out->push_back(runs[r])) overflow = true;
  }
  return overflow ? Status::CapacityExceeded : Status::Ok;
}

}  // namespace dodge
