#include "dodge/map/static_map_params.hpp"

#include <cmath>

namespace dodge {

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

Status validate(const StaticMapParams& p) {
  const bool ok = positive(p.cell_size_m) && p.cell_size_m >= kMinStaticMapCellM &&
                  p.cell_size_m <= kMaxStaticMapCellM && positive(p.keep_time_s) &&
                  positive(p.query_radius_m) && std::isfinite(p.clear_margin_m) &&
                  p.clear_margin_m >= 0.0 && p.window_side_cells >= 1 &&
                  p.window_side_cells <= kMaxStaticMapSide && p.min_hits >= 1 &&
                  p.min_return_pixels >= 1 && p.extent_memory_frames >= 1 &&
                  std::isfinite(p.track_min_static_age_s) && p.track_min_static_age_s >= 0.0 &&
                  positive(p.slab_height_m) && p.slab_height_m <= 2.0 &&
                  std::isfinite(p.slab_floor_m) && p.min_slab_pixels >= 1 &&
                  std::isfinite(p.point_extent_m) && p.point_extent_m >= 0.0 &&
                  std::isfinite(p.surface_run_m) && p.surface_run_m >= 0.0 &&
                  std::isfinite(p.min_hit_fraction) && p.min_hit_fraction >= 0.0 &&
                  p.min_hit_fraction <= 1.0;
  return ok ? Status::Ok : Status::InvalidInput;
}

}  // namespace dodge
