#include "dodge/map/route_params.hpp"

#include "dodge/param/range_check.hpp"

namespace dodge {

Status validate(const RouteParams& p) {
  if (!param::in_declared_ranges(p)) return Status::InvalidInput;
  return p.proximity_m >= p.blocked_clearance_m ? Status::Ok : Status::InvalidInput;
}

}  // namespace dodge
