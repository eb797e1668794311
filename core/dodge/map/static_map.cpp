#include "dodge/map/static_map.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/map/column_pass.hpp"
#include "dodge/map/nearest_cells.hpp"
#include "dodge/map/surface_bins.hpp"
#include "dodge/math/symmetric.hpp"
#include "dodge/validate.hpp"

namespace dodge {

namespace {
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

}  // namespace

StaticMap::StaticMap(const StaticMapParams& params)
    : params_(params), init_status_(validate(params)) {
  if (init_status_ == Status::Ok) side_ = params.window_side_cells;
  std::fill(bin_run_end_, bin_run_end_ + 256, kNoRun);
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
  // What was seen occupied (each point grown along its ray, observe()), within the square.
  box.min_w = Vec3(std::fmax(cell.ix * s, cell.x_lo_m), std::fmax(cell.iy * s, cell.y_lo_m),
                   cell.z_min_m);
  box.max_w = Vec3(std::fmin((cell.ix + 1) * s, cell.x_hi_m),
                   std::fmin((cell.iy + 1) * s, cell.y_hi_m), cell.z_max_m);
  box.id = slot;
  box.sigma_m = std::sqrt(std::fmax(0.0, cell.pose_var_m2));
  return box;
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

void StaticMap::observe(double x_w, double y_w, double half_x_m, double half_y_m,
                        double z_lo_m, double z_hi_m, std::uint16_t slabs, bool whole_square,
                        const PoseEstimate& pose) {
  const Vec3& mav_p_w = pose.p_w;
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
  // This observation's extent: the point's, or the whole square for a footprint.
  const double x_lo = whole_square ? ix * s : x_w - half_x_m;
  const double x_hi = whole_square ? (ix + 1) * s : x_w + half_x_m;
  const double y_lo = whole_square ? iy * s : y_w - half_y_m;
  const double y_hi = whole_square ? (iy + 1) * s : y_w + half_y_m;
  if (first_of_frame) {
    // A new frame's extent enters the running mean with weight 1 / min(frames, memory); later
    // points of the same frame move the mean by what they widen that frame's extent.
    const int frames = std::min(cell.hits + 1, params_.extent_memory_frames);
    cell.frame_weight = 1.0 / frames;
    cell.frame_x_lo_m = x_lo;
    cell.frame_x_hi_m = x_hi;
    cell.frame_y_lo_m = y_lo;
    cell.frame_y_hi_m = y_hi;
    const double pose_var = 0.5 * (pose.sigma_p_w(0, 0) + pose.sigma_p_w(1, 1));
    if (cell.hits == 0) {
      cell.pose_var_m2 = pose_var;
      cell.x_lo_m = x_lo;
      cell.x_hi_m = x_hi;
      cell.y_lo_m = y_lo;
      cell.y_hi_m = y_hi;
    } else {
      cell.pose_var_m2 += cell.frame_weight * (pose_var - cell.pose_var_m2);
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
  if (!whole_square) cell.from_structure = true;
  cell.last_seen_t_s = t_s_;
}

int StaticMap::structure_cells_around(const Vec3& p_w, double inner_half_m,
                                      double outer_half_m) const {
  if (!all_finite(p_w) || !(inner_half_m >= 0.0) || !(outer_half_m >= inner_half_m)) return 0;
  if (!(std::fabs(p_w.x()) <= kMaxStaticMapCoordinateM && std::fabs(p_w.y()) <= kMaxStaticMapCoordinateM))
    return 0;
  int count = 0;
  const double s = params_.cell_size_m;
  const double reach = std::fmin(outer_half_m, 0.5 * kMaxStructureScanCells * s);
  const auto ix0 = static_cast<std::int32_t>(std::floor((p_w.x() - reach) / s));
  const auto iy0 = static_cast<std::int32_t>(std::floor((p_w.y() - reach) / s));
  const auto ix1 = static_cast<std::int32_t>(std::floor((p_w.x() + reach) / s));
  const auto iy1 = static_cast<std::int32_t>(std::floor((p_w.y() + reach) / s));
  for (std::int32_t iy = iy0; iy <= iy1; ++iy)
    for (std::int32_t ix = ix0; ix <= ix1; ++ix) {
      const StaticCell& c = cells_[slot_of(ix, iy)];
      if (!(c.occupied && c.ix == ix && c.iy == iy && c.from_structure && reported(c))) continue;
      const double dx = std::fabs((ix + 0.5) * s - p_w.x()), dy = std::fabs((iy + 0.5) * s - p_w.y());
      if (std::fmax(dx, dy) > inner_half_m && std::fmax(dx, dy) <= outer_half_m) ++count;
    }
  return count;
}

double StaticMap::mapped_structure_fraction(const Detection& d, const CameraIntrinsics& k,
                                            const UDepthMap& u_map, const DepthBins& bins,
                                            const PoseEstimate& pose) const {
  if (!all_finite(pose.p_w) || !(std::fabs(pose.p_w.x()) <= kMaxStaticMapCoordinateM &&
                                 std::fabs(pose.p_w.y()) <= kMaxStaticMapCoordinateM))
    return 0.0;
  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  const double s = params_.cell_size_m;
  const double half_h = 0.5 * std::fabs(d.size_w.z());
  const std::uint16_t heights = slab_mask(d.p_w.z() - half_h, d.p_w.z() + half_h);
  const int group = u_map.column_group();
  const int col_first = std::max(0, d.u_left / group);
  const int col_last = std::min(u_map.columns() - 1, d.u_right / group);
  int points = 0, on_structure = 0;
  for (int c = col_first; c <= col_last; ++c) {
    const double u_centre = 0.5 * (u_map.first_u(c) + u_map.last_u(c));
    std::uint8_t surface[kMaxDepthBins];
    if (map_detail::surface_bins(u_map, bins, c, d.d_top_m, d.d_bottom_m, surface) == 0) continue;
    for (int b = 0; b < u_map.bins(); ++b) {
      if (!surface[b]) continue;
      const double depth_m = bins.center_m(b);
      ++points;
      const Vec3 p_w = map_detail::column_point_w(k, pose, r_wb, u_centre, depth_m, d.p_b.z());
      const auto ix = static_cast<std::int32_t>(std::floor(p_w.x() / s));
      const auto iy = static_cast<std::int32_t>(std::floor(p_w.y() / s));
      bool found = false;
      for (std::int32_t jy = iy - 1; jy <= iy + 1 && !found; ++jy)
        for (std::int32_t jx = ix - 1; jx <= ix + 1 && !found; ++jx) {
          const StaticCell& cell = cells_[slot_of(jx, jy)];
          found = cell.occupied && cell.ix == jx && cell.iy == jy && cell.from_structure &&
                  reported(cell) && (cell.slabs & heights) != 0;
        }
      on_structure += found;
    }
  }
  return points > 0 ? static_cast<double>(on_structure) / points : 0.0;
}

Status StaticMap::boxes_near(const Vec3& p_w, double radius_m, StaticBoxList* out) const {
  if (out == nullptr || !all_finite(p_w) || !(std::isfinite(radius_m) && radius_m > 0.0))
    return Status::InvalidInput;
  NearestCells<kMaxStaticBoxes> nearest(kMaxStaticBoxes);
  for (int i = 0; i < slot_count(); ++i) {
    const StaticCell& cell = cells_[i];
    if (!reported(cell)) continue;
    const NearCell n{cell_square_distance_m(cell.ix, cell.iy, params_.cell_size_m, p_w), cell.ix,
                     cell.iy, i};
    if (n.distance_m <= radius_m) nearest.offer(n);
  }
  nearest.sort();
  bool overflow = nearest.overflowed();
  // One box per run of occupied slabs, nearest cells first, while the list has room.
  out->clear();
  StaticBox runs[kStaticMapSlabs];
  for (int j = 0; j < nearest.size(); ++j) {
    const int n = slab_boxes_of(cells_[nearest[j].slot], nearest[j].slot, runs, kStaticMapSlabs);
    for (int r = 0; r < n; ++r)
      if (!out->push_back(runs[r])) overflow = true;
  }
  return overflow ? Status::CapacityExceeded : Status::Ok;
}

}  // namespace dodge
