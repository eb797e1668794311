#include "dodge/map/route_params.hpp"

#include <cmath>

namespace dodge {

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }
}  // namespace

Status validate(const RouteParams& p) {
  const bool ok = p.window_side_cells >= 8 && p.window_side_cells <= kMaxRouteSide &&
                  positive(p.blocked_clearance_m) && positive(p.proximity_m) &&
                  p.proximity_m >= p.blocked_clearance_m && std::isfinite(p.blocked_cost) &&
                  p.blocked_cost >= 1.0 && non_negative(p.proximity_cost) &&
                  non_negative(p.height_band_m) && positive(p.lookahead_m) &&
                  non_negative(p.hysteresis) && p.hysteresis <= 0.9;
  return ok ? Status::Ok : Status::InvalidInput;
}

}  // namespace dodge
