#include "dodge/track/tracker_params.hpp"

#include "dodge/param/range_check.hpp"

namespace dodge {

Status validate(const TrackerParams& p) {
  if (!param::in_declared_ranges(p)) return Status::InvalidInput;
  const bool ordered = p.confirm_hits <= p.confirm_window &&
                       p.fov_min_range_m < p.fov_max_range_m &&
                       p.dynamic_speed_off_mps < p.dynamic_speed_on_mps &&
                       p.manoeuvre_nis_off < p.manoeuvre_nis_on;
  return ordered ? Status::Ok : Status::InvalidInput;
}

}  // namespace dodge
