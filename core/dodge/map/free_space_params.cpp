#include "dodge/map/free_space_params.hpp"

#include "dodge/param/range_check.hpp"

namespace dodge {

Status validate(const FreeSpaceParams& p) {
  if (!param::in_declared_ranges(p)) return Status::InvalidInput;
  // The frontier's square round the MAV fits in the window (no two of its cells share a slot).
  const double window_m = p.window_side_cells * p.cell_size_m;
  return 2.0 * p.frontier_radius_m + 2.0 * p.cell_size_m <= window_m ? Status::Ok
                                                                      : Status::InvalidInput;
}

}  // namespace dodge
