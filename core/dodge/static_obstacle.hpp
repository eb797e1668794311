#pragma once
// What the planner avoids that does not move: axis-aligned boxes in the world frame W, each a
// part of a wall, a piece of furniture or a static track's footprint, as the depth images
// showed it (the static map, core/dodge/map). Moving obstacles are PredictedObstacle
// (prediction.hpp) with their chance constraints; static boxes get the separating half-spaces
// of plan/static_constraint.hpp and do not compete with them for the MPC's obstacle slots.
#include "dodge/capacity.hpp"
#include "dodge/fixed_vector.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct StaticBox {
  Vec3 min_w = Vec3::Zero();  // lower corner in W, metres
  Vec3 max_w = Vec3::Zero();  // upper corner, >= min_w in every axis
  int id = -1;                // the source's key (map cell or track id), for logs only
  // Standard deviation of its position in W, per axis (>= 0): the pose's uncertainty when the
  // map saw it (the mean of the horizontal variances over its frames). Where the MAV's own
  // estimate now puts it relative to the box has this error besides the estimate's.
  double sigma_m = 0.0;
  // Never-seen space (the known-free space's frontier, core/dodge/map/free_space.hpp), not a
  // seen object: its faces share the FOV rows' slack and penalty, so a walker's chance row is
  // not given up for it.
  bool unknown = false;
};

// The boxes near the MAV for one MPC step, nearest first.
using StaticBoxList = FixedVector<StaticBox, kMaxStaticBoxes>;

}  // namespace dodge
