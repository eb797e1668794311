#include "dodge/plan/mpc_params.hpp"

#include "dodge/param/range_check.hpp"

namespace dodge::plan {

Status validate(const MpcParams& p) {
  if (!param::in_declared_ranges(p)) return Status::InvalidInput;
  for (int i = 0; i < 3; ++i)
    if (!(p.workspace.min_w[i] < p.workspace.max_w[i])) return Status::InvalidInput;
  if (!(p.yaw_look_at_near_m <= p.yaw_look_at_far_m)) return Status::InvalidInput;
  return Status::Ok;
}

}  // namespace dodge::plan
