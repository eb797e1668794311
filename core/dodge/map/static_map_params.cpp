#include "dodge/map/static_map_params.hpp"

#include "dodge/param/range_check.hpp"

namespace dodge {

Status validate(const StaticMapParams& p) {
  return param::in_declared_ranges(p) ? Status::Ok : Status::InvalidInput;
}

}  // namespace dodge
