#include "dodge/detect/detector_params.hpp"

#include <cmath>

#include "dodge/detect/depth_bins.hpp"

namespace dodge {
namespace {

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }
bool fraction(double v) { return std::isfinite(v) && v > 0.0 && v < 1.0; }

}  // namespace

Status validate(const DetectorParams& p) {
  const bool range_ok = finite_positive(p.near_m) && std::isfinite(p.far_m) &&
                        p.far_m > p.near_m && p.far_m <= kMaxFarLimitM;
  if (!range_ok) return Status::InvalidInput;
  const int bins = DepthBins::count_for(p.near_m, p.far_m, p.bin_size_m, p.bin_growth_per_m);
  if (bins < 1 || bins > kMaxDepthBins) return Status::InvalidInput;
  const bool group_ok = p.column_group == 1 || p.column_group == 2 || p.column_group == 4 ||
                        p.column_group == 8;
  const bool poi_ok = finite_positive(p.obstacle_height_threshold_m) &&
                      fraction(p.poi_max_column_fraction) &&
                      fraction(p.candidate_fraction) && p.bin_gap >= 0 && p.bin_gap <= 4;
  const bool ground_ok = std::isfinite(p.ground_z_w) && finite_non_negative(p.ground_clearance_m);
  const bool filter_ok = finite_non_negative(p.min_width_m) && p.min_pixels >= 1;
  const bool extent_ok = fraction(p.front_quantile) && fraction(p.back_quantile) &&
                         p.front_quantile < p.back_quantile && fraction(p.row_fill_fraction) &&
                         p.min_row_pixels >= 1 && p.row_gap_px >= 0;
  const bool flags_ok = p.border_margin_px >= 0 && finite_positive(p.structure_min_width_m) &&
                        finite_positive(p.structure_min_height_m) &&
                        finite_positive(p.structure_min_thickness_m);
  const bool sigma_ok = finite_positive(p.stereo_baseline_m) &&
                        finite_non_negative(p.stereo_subpixel) &&
                        finite_non_negative(p.depth_sigma_gain) &&
                        finite_positive(p.depth_sigma_floor_m) &&
                        finite_non_negative(p.pixel_sigma_px) &&
                        finite_positive(p.lateral_sigma_floor_m) &&
                        finite_positive(p.size_sigma_floor_m) &&
                        finite_non_negative(p.size_sigma_gain) &&
                        finite_non_negative(p.size_pixel_sigma_px) &&
                        finite_non_negative(p.cut_position_sigma_m);
  return (ground_ok && group_ok && poi_ok && filter_ok && extent_ok && flags_ok && sigma_ok)
             ? Status::Ok
             : Status::InvalidInput;
}

}  // namespace dodge
