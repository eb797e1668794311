#include "dodge/plan/warm_start.hpp"

namespace dodge::plan {

void MpcWarmStart::record_step(const QpLayout& layout, const int* obstacle_ids,
                               const MpcProblem& problem) {
  valid_ = true;
  layout_ = layout;
  for (int o = 0; o < layout.num_obstacles; ++o) obstacle_ids_[o] = obstacle_ids[o];
  for (int k = 0; k <= layout.num_stages; ++k) {
    static_count_[k] = problem.static_faces[k].count;
    for (int j = 0; j < problem.static_faces[k].count; ++j)
      static_ids_[k][j] = problem.static_faces[k].face[j].box_id;
  }
}

void MpcWarmStart::shift(bool plan_shifted_by_one, const QpLayout& now, const int* obstacle_ids,
                         const MpcProblem& problem, MpcActiveSet* warm) const {
  warm->clear();
  if (!valid_ || !plan_shifted_by_one) return;
  const QpLayout& old = layout_;
  if (old.num_stages != now.num_stages || old.state_rows_per_stage != now.state_rows_per_stage)
    return;
  const int n = now.num_stages;
  // The shifted plan's stage k was stage k + 1 of the last one; the last stage repeats.
  auto input_from = [n](int k) { return k + 1 < n ? k + 1 : n - 1; };  // inputs: k = 0..N-1
  auto row_from = [n](int k) { return k + 1 <= n ? k + 1 : n; };       // rows: k = 1..N
  auto shift_rows = [&](RowKind kind, int item_now, int item_old) {
    for (int k = 1; k <= n; ++k)
      warm->rows[now.row(kind, k, item_now)] = active_.rows[old.row(kind, row_from(k), item_old)];
  };
  auto keep_slack = [&](VarKind kind, int item_now, int item_old) {
    warm->bounds[now.slack_var(kind, item_now)] = active_.bounds[old.slack_var(kind, item_old)];
  };
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < kInputDim; ++i)
      warm->bounds[now.input_var(k, i)] = active_.bounds[old.input_var(input_from(k), i)];
  for (int o = 0; o < now.num_obstacles; ++o) {
    int match = -1;
    for (int p = 0; p < old.num_obstacles; ++p)
      if (obstacle_ids_[p] == obstacle_ids[o]) match = p;
    if (match < 0) continue;
    keep_slack(VarKind::ChanceSlack, o, match);
    shift_rows(RowKind::Chance, o, match);
    if (!now.has_rows(RowKind::Braking) || !old.has_rows(RowKind::Braking)) continue;
    keep_slack(VarKind::BrakingSlack, o, match);
    shift_rows(RowKind::Braking, o, match);
  }
  keep_slack(VarKind::FovSlack, 0, 0);
  for (int s = 0; s < now.state_rows_per_stage; ++s) shift_rows(RowKind::State, s, s);
  // Static faces: the same box at the same face slot of the shifted stage.
  if (now.has_static_slack() && old.has_static_slack()) {
    // Each block takes the old bound of the block its last stage shifts from.
    for (int k = 1; k <= n; ++k)
      keep_slack(VarKind::StaticSlack, now.static_block(k), old.static_block(row_from(k)));
    for (int k = 1; k <= n; ++k) {
      const StaticFaces& faces = problem.static_faces[k];
      const int from = row_from(k);
      for (int j = 0; j < faces.count && j < static_count_[from]; ++j)
        if (static_ids_[from][j] == faces.face[j].box_id)
          warm->rows[now.row(RowKind::Static, k, j)] =
              active_.rows[old.row(RowKind::Static, from, j)];
    }
  }
  if (now.has_rows(RowKind::Fov) && old.has_rows(RowKind::Fov))
    for (int j = 0; j < kNumFovPlanes; ++j) shift_rows(RowKind::Fov, j, j);
}

}  // namespace dodge::plan
