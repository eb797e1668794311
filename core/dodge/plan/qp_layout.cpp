#include "dodge/plan/qp_layout.hpp"

#include <cmath>

#include "dodge/plan/speed_polygon.hpp"

namespace dodge::plan {

namespace {
constexpr double kInfinity = INFINITY;
}  // namespace

RowIndex QpLayout::decode_row(int r) const {
  RowIndex index;
  for (RowKind kind : kRowKinds) {
    if (r < rows_begin(kind) || r >= rows_end(kind)) continue;
    const int offset = r - rows_begin(kind);
    index.kind = kind;
    index.stage = 1 + offset / rows_per_stage(kind);
    index.item = offset % rows_per_stage(kind);
    return index;
  }
  index.stage = -1;  // not a row of this layout
  return index;
}

VarIndex QpLayout::decode_var(int c) const {
  VarIndex index;
  if (c < num_inputs) {
    index.kind = VarKind::Input;
    index.stage = c / kInputDim;
    index.item = c % kInputDim;
  } else if (c < slack_fov) {
    index.kind = VarKind::ChanceSlack;
    index.item = c - slack_obstacle;
  } else if (c == slack_fov) {
    index.kind = VarKind::FovSlack;
  } else if (c < slack_braking + num_braking) {
    index.kind = VarKind::BrakingSlack;
    index.item = c - slack_braking;
  } else {
    index.kind = VarKind::StaticSlack;
    index.item = c - slack_static;
  }
  return index;
}

QpLayout make_layout(const MpcParams& params, int num_stages, int num_obstacles,
                     int static_faces_per_stage) {
  QpLayout l;
  l.num_stages = num_stages;
  l.num_obstacles = num_obstacles;
  l.num_inputs = kInputDim * num_stages;
  l.slack_obstacle = l.num_inputs;
  l.slack_fov = l.num_inputs + num_obstacles;
  l.slack_braking = l.slack_fov + 1;
  // A build without the braking rows has no room for them (validate_dims rejects the params).
  l.num_braking = kMpcDims.braking_rows && params.braking.enabled ? num_obstacles : 0;
  l.slack_static = l.slack_braking + l.num_braking;
  l.num_static_faces = static_faces_per_stage;
  l.num_fov_planes = params.fov.enabled ? kMpcDims.fov_planes_per_stage : 0;
  l.num_static_slacks = static_faces_per_stage > 0
                            ? (num_stages < kMaxStaticSlacks ? num_stages : kMaxStaticSlacks)
                            : 0;
  l.num_vars = l.slack_static + l.num_static_slacks;
  int s = 0;
  auto single = [&l](int row, int index, double lo, double hi) {
    l.state_index[row] = index;
    l.state_weight[row] = 1.0;
    l.state_index_b[row] = index;
    l.state_weight_b[row] = 0.0;
    l.state_min[row] = lo;
    l.state_max[row] = hi;
  };
  // |(vx, vy)| <= max_vxy as an inscribed polygon (speed_polygon.hpp), then |vz| <= max_vz.
  const double vb = speed_polygon_bound(params.limits.max_vxy_mps);
  for (int j = 0; j < kSpeedPolygonRows; ++j, ++s) {
    const SpeedPolygonRow row = speed_polygon_row(j);
    single(s, kVx, -vb, vb);
    l.state_weight[s] = row.cos_theta;
    l.state_index_b[s] = kVy;
    l.state_weight_b[s] = row.sin_theta;
  }
  single(s++, kVz, -params.limits.max_vz_mps, params.limits.max_vz_mps);
  for (int i = 0; i < 3; ++i) {
    const double lo = params.workspace.min_w[i], hi = params.workspace.max_w[i];
    // An infinite side is no wall: no row when both are.
    if (!std::isfinite(lo) && !std::isfinite(hi)) continue;
    single(s, kPx + i, 0.0, 0.0);
    l.state_min[s] = std::isfinite(lo) ? lo : -kInfinity;
    l.state_max[s] = std::isfinite(hi) ? hi : kInfinity;
    ++s;
  }
  l.state_rows_per_stage = s;
  l.chance_row = 0;
  l.state_row = num_obstacles * num_stages;
  l.braking_row = l.state_row + s * num_stages;
  l.fov_row = l.braking_row + l.num_braking * num_stages;
  l.static_row = l.fov_row + l.num_fov_planes * num_stages;
  l.num_rows = l.static_row + static_faces_per_stage * num_stages;
  return l;
}

}  // namespace dodge::plan
