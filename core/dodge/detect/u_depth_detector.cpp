#include "dodge/detect/u_depth_detector.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/detect/detection_uncertainty.hpp"
#include "dodge/detect/obstacle_box.hpp"
#include "dodge/detect/world_transform.hpp"
#include "dodge/validate.hpp"

namespace dodge {
namespace {

static_assert(kMaxRegionCandidates <= 127, "cell_candidate_ holds a candidate index in int8");

int to_mm(double m) { return static_cast<int>(std::lround(m * 1000.0)); }

}  // namespace

UDepthDetector::UDepthDetector(const DetectorParams& params) : params_(params) {
  configuration_ = bins_.configure(params_);
}

Status UDepthDetector::detect(const DepthImageView& image, const CameraIntrinsics& intrinsics,
                              const PoseEstimate& pose, DetectionList& out) {
  if (!ok(configuration_) || !ok(validate(image)) || !ok(validate(intrinsics)) ||
      !ok(validate(pose)))
    return Status::InvalidInput;

  info_ = DetectorInfo{};
  out.clear();
  ground_.configure(pose, intrinsics, image.width, image.height, params_);
  map_.build(image, bins_, ground_, params_, intrinsics.fx);  // eq. 1
  grouping_.group(map_, params_.bin_gap);
  info_.pixels_in_range = map_.pixels_in_range();
  info_.poi_cells = map_.poi_cells();
  info_.poi_runs = grouping_.run_count();
  info_.regions = grouping_.region_count();

  select_candidates(intrinsics.fx);
  label_candidate_cells();
  column_range_scales(intrinsics, image.width, column_scales_);
  for (int u = 0; u < image.width; ++u)
    column_scales_q14_[u] = static_cast<std::uint32_t>(
        std::min(65535L, std::lround(column_scales_[u] * 16384.0)));
  fine_first_mm_ = to_mm(params_.near_m);
  fine_bins_ = std::min(kMaxFineBins, (to_mm(1.5 * params_.far_m) - fine_first_mm_) / kFineBinMm + 1);
  for (int c = 0; c < candidates_.size(); ++c) {
    Detection d;
    d.t_s = image.t_s;
    if (!measure(image, intrinsics, pose, c, d)) continue;
    if (!out.push_back(d)) {
      ++info_.regions_dropped;
      continue;
    }
    info_.structures += d.structure ? 1 : 0;
  }
  // Candidates came nearest-first by U-map bin; order the boxes by their measured depth
  // (insertion sort: stable, and std::stable_sort may allocate).
  for (int i = 1; i < out.size(); ++i)
    for (int j = i; j > 0 && out[j].p_b.x() < out[j - 1].p_b.x(); --j) std::swap(out[j], out[j - 1]);
  info_.detections = out.size();
  info_.status = info_.regions_dropped > 0 ? Status::CapacityExceeded : Status::Ok;
  return info_.status;
}

// Regions big enough to be an obstacle, the nearest kMaxRegionCandidates of them.
void UDepthDetector::select_candidates(double fx) {
  candidates_.clear();
  for (int r = 0; r < grouping_.region_count(); ++r) {
    const URegion& region = grouping_.region(r);
    const int u_l = map_.first_u(region.col_left), u_r = map_.last_u(region.col_right);
    // Width at the region's far edge: the most a region of these columns can be.
    const double width_m = (u_r - u_l + 1) * bins_.upper_m(region.bin_bottom) / fx;
    if (region.pixels < params_.min_pixels || width_m < params_.min_width_m) {
      ++info_.regions_too_small;
      continue;
    }
    const Candidate c{r, region.bin_top};
    if (candidates_.full()) {
      if (candidates_.back().bin_top <= c.bin_top) {
        ++info_.regions_dropped;
        continue;
      }
      candidates_.pop_back();
      ++info_.regions_dropped;
    }
    // Insert keeping (bin_top, region) order: deterministic, nearest first.
    candidates_.push_back(c);
    for (int i = candidates_.size() - 1; i > 0 && candidates_[i - 1].bin_top > c.bin_top; --i)
      std::swap(candidates_[i - 1], candidates_[i]);
  }
}

void UDepthDetector::label_candidate_cells() {
  // Cells in the U-map's layout (stride bins + 1): the spare cell of no-bin pixels stays -1.
  const int bins = map_.bins(), stride = bins + 1;
  std::fill(cell_candidate_, cell_candidate_ + map_.columns() * stride, std::int8_t{-1});
  for (int c = 0; c < candidates_.size(); ++c) {
    const int region = candidates_[c].region;
    for (int i = 0; i < grouping_.run_count(); ++i) {
      if (grouping_.region_of_run(i) != region) continue;
      const PoiRun& run = grouping_.run(i);
      for (int b = run.bin_lo; b <= run.bin_hi; ++b)
        cell_candidate_[run.col * stride + b] = static_cast<std::int8_t>(c);
    }
  }
  // Each run's cells one bin nearer and farther too, unless another region holds them: the
  // silhouette of a curved obstacle spreads thinly over the next bins, below the candidate
  // threshold, and without it rho_b (the back quantile) would be cut short.
  for (int c = 0; c < candidates_.size(); ++c) {
    const int region = candidates_[c].region;
    for (int i = 0; i < grouping_.run_count(); ++i) {
      if (grouping_.region_of_run(i) != region) continue;
      const PoiRun& run = grouping_.run(i);
      for (int b : {run.bin_lo - 1, run.bin_hi + 1}) {
        if (b < 0 || b >= bins || cell_candidate_[run.col * stride + b] >= 0) continue;
        if (!map_.is_candidate(run.col, b))
          cell_candidate_[run.col * stride + b] = static_cast<std::int8_t>(c);
      }
    }
  }
}

// Histogram (1 cm bins) of the horizontal ranges of the pixels in the candidate's cells.
long UDepthDetector::region_range_histogram(const DepthImageView& image, int candidate,
                                            int u_left, int u_right, int v_top, int v_bottom,
                                            int row_step) {
  // Locals: the histogram's stores could alias the members.
  std::uint32_t* histogram = fine_histogram_;
  const int fine_bins = fine_bins_;
  std::fill(histogram, histogram + fine_bins, 0u);
  const int* cells = map_.column_cells();
  const std::int8_t* cell_candidate = cell_candidate_;
  const std::uint32_t* scales = column_scales_q14_;
  const auto me = static_cast<std::int8_t>(candidate);
  // Fixed point: range_mm * 16384 = depth_mm * scale_q14, below 2^32 as scale_q14 <= 65535;
  // the fine bin floor(floor(q / 16384) / 10) is floor(q / (16384 * 10)).
  const std::uint32_t first_q14 = static_cast<std::uint32_t>(fine_first_mm_) << 14;
  constexpr std::uint32_t kFineBinQ14 = 16384u * kFineBinMm;
  const std::uint32_t last = static_cast<std::uint32_t>(fine_bins - 1);
  const long stride = image.stride;
  long total = 0;
  // Branch-free: every pixel adds 1 (its cell is the candidate's) or 0 to its range's bin.
  for (int v = v_top; v <= v_bottom; v += row_step) {
    const std::uint16_t* row = image.data + v * stride;
    const std::uint8_t* pixel_bins = map_.pixel_bins_row(v);
    int row_total = 0;
    for (int u = u_left; u <= u_right; ++u) {
      const int mine = cell_candidate[cells[u] + pixel_bins[u]] == me;  // spare cell: -1
      // A pixel in a bin has depth >= near and scale >= 1, so range_q14 >= first_q14; for the
      // others (which add 0) the difference may wrap, and min() keeps the index in range.
      const std::uint32_t i = std::min((row[u] * scales[u] - first_q14) / kFineBinQ14, last);
      histogram[i] += static_cast<std::uint32_t>(mine);
      row_total += mine;
    }
    total += row_total;
  }
  return total;
}

bool UDepthDetector::measure(const DepthImageView& image, const CameraIntrinsics& k,
                             const PoseEstimate& pose, int candidate, Detection& d) {
  const URegion& region = grouping_.region(candidates_[candidate].region);
  const int u_l = map_.first_u(region.col_left), u_r = map_.last_u(region.col_right);
  // A first estimate from every 4th row is enough to place eq. 3's window.
  long total = region_range_histogram(image, candidate, u_l, u_r, 0, image.height - 1, 4);
  if (total <= 0) {
    ++info_.regions_without_rows;
    return false;
  }
  RangeExtent extent = range_extent_from_histogram(fine_histogram_, fine_bins_, fine_first_mm_,
                                                   total, params_.front_quantile,
                                                   params_.back_quantile);
  HorizontalBox box = horizontal_box(extent, u_l, u_r, k);  // eq. 2

  // Eq. 3: rows of [u_l, u_r] with range in [rho_t, rho_t + l].
  const VerticalExtent rows =
      vertical_extent(image, map_, u_l, u_r, extent.front_m, extent.front_m + box.thickness_m,
                      column_scales_, params_, window_mm_, row_counts_);
  if (!rows.found) {
    ++info_.regions_without_rows;
    return false;
  }
  // Eq. 2 again on the obstacle's own rows: surfaces above or below it in the same cells (a
  // ceiling behind a person's head) no longer stretch its depth span. A structure (already
  // too wide or thick) is not tracked and keeps the first estimate: this saves a pass over
  // most of the image for every wall in view.
  const bool structure_sized = box.width_m > params_.structure_min_width_m ||
                               box.thickness_m > params_.structure_min_thickness_m;
  if (!structure_sized)
    total = region_range_histogram(image, candidate, u_l, u_r, rows.v_top, rows.v_bottom, 1);
  if (!structure_sized && total > 0) {
    extent = range_extent_from_histogram(fine_histogram_, fine_bins_, fine_first_mm_, total,
                                         params_.front_quantile, params_.back_quantile);
    box = horizontal_box(extent, u_l, u_r, k);
  }
  double z_b = 0.0, h_b = 0.0;
  vertical_box(rows, box.x_m, extent.back_m * std::cos(box.bearing_rad), k, z_b, h_b);

  d.p_b = Vec3(box.x_m, box.y_m, z_b);
  d.size_b = Vec3(box.thickness_m, box.width_m, h_b);
  d.u_left = u_l;
  d.u_right = u_r;
  d.v_top = rows.v_top;
  d.v_bottom = rows.v_bottom;
  d.d_top_m = bins_.lower_m(region.bin_top);
  d.d_bottom_m = bins_.upper_m(region.bin_bottom);
  d.pixel_count = static_cast<int>(total);
  const int m = params_.border_margin_px;
  d.cut.left = u_l <= m;
  d.cut.right = u_r >= image.width - 1 - m;
  d.cut.top = rows.v_top <= m;
  d.cut.bottom = rows.v_bottom >= image.height - 1 - m;
  d.cut.range_near = region.bin_top == 0;
  d.cut.range_far = region.bin_bottom == map_.bins() - 1;
  const bool cut_vertical = d.cut.top || d.cut.bottom;

  const Mat3 sigma_p_b =
      position_covariance_b(d.p_b, k, params_) + cut_box_covariance_b(cut_vertical, params_);
  to_world(sigma_p_b, size_covariance_b(d.p_b, k, params_), pose, d);  // eq. 4
  d.structure = d.size_w.x() > params_.structure_min_thickness_m ||
                d.size_w.y() > params_.structure_min_width_m ||
                d.size_w.z() > params_.structure_min_height_m;
  return true;
}

}  // namespace dodge
