// MpcWarmStart (warm_start.hpp): the last active set shifted one stage onto the next QP, each
// obstacle's rows and slacks following its track id, each static face its box id and slot;
// a cold start where the plan was not shifted by one or the horizon changed.
#include <catch2/catch.hpp>
#include <memory>

#include "dodge/plan/warm_start.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {

// A state for every (kind, stage, item), so that a row taken from the wrong place shows.
qp::ActiveState warm_pattern(int kind, int stage, int item) {
  // A hash rather than a linear pattern: every shift or swap of stages, items or kinds changes
  // some of the states.
  const unsigned h = unsigned(kind * 31 + stage * 17 + item * 13 + 1) * 2654435761u;
  const unsigned v = (h >> 16) % 3;
  return v == 0 ? qp::ActiveState::Inactive
                : (v == 1 ? qp::ActiveState::AtLower : qp::ActiveState::AtUpper);
}

struct WarmStartFixture {
  MpcParams params;
  std::unique_ptr<MpcProblem> problem = std::make_unique<MpcProblem>();
  QpLayout layout;
  MpcActiveSet last;
  MpcWarmStart warm_start;
  static constexpr int kStages = 6;
  WarmStartFixture() {
    params.braking.enabled = kMpcDims.braking_rows;
    problem->num_stages = kStages;
    for (int k = 1; k <= kStages; ++k) {
      problem->static_faces[k].count = 2;
      problem->static_faces[k].face[0].box_id = 40 + k;  // a box per stage in slot 0
      problem->static_faces[k].face[1].box_id = 99;      // the same box in slot 1 throughout
    }
    layout = make_layout(params, kStages, 2, 2);
    for (RowKind kind : kRowKinds)
      for (int k = 1; k <= kStages; ++k)
        for (int item = 0; item < layout.rows_per_stage(kind); ++item)
          last.rows[layout.row(kind, k, item)] = warm_pattern(int(kind), k, item);
    for (int c = 0; c < layout.num_vars; ++c) {
      const VarIndex v = layout.decode_var(c);
      last.bounds[c] = warm_pattern(10 + int(v.kind), v.stage, v.item);
    }
    const int ids[] = {7, 9};
    warm_start.record_active_set(last);
    warm_start.record_step(layout, ids, *problem);
  }
};
}  // namespace

TEST_CASE("the warm start shifts every row a stage and follows the obstacles' ids", "[plan]") {
  WarmStartFixture f;
  const int n = WarmStartFixture::kStages;
  const int now_ids[] = {9, 11};  // 9 moved to slot 0; 11 is new
  auto warm = std::make_unique<MpcActiveSet>();
  f.warm_start.shift(true, f.layout, now_ids, *f.problem, warm.get());
  const QpLayout& l = f.layout;
  auto from = [n](int k) { return k < n ? k + 1 : n; };
  for (int k = 1; k <= n; ++k) {
    for (int s = 0; s < l.state_rows_per_stage; ++s)
      REQUIRE(warm->rows[l.row(RowKind::State, k, s)] == warm_pattern(int(RowKind::State), from(k), s));
    for (int j = 0; j < l.rows_per_stage(RowKind::Fov); ++j)
      REQUIRE(warm->rows[l.row(RowKind::Fov, k, j)] == warm_pattern(int(RowKind::Fov), from(k), j));
    // Track 9 was obstacle 1; track 11 has no past: inactive.
    REQUIRE(warm->rows[l.row(RowKind::Chance, k, 0)] == warm_pattern(int(RowKind::Chance), from(k), 1));
    REQUIRE(warm->rows[l.row(RowKind::Chance, k, 1)] == qp::ActiveState::Inactive);
    if (l.has_rows(RowKind::Braking)) {
      REQUIRE(warm->rows[l.row(RowKind::Braking, k, 0)] ==
              warm_pattern(int(RowKind::Braking), from(k), 1));
      REQUIRE(warm->rows[l.row(RowKind::Braking, k, 1)] == qp::ActiveState::Inactive);
    }
    // Slot 0 holds another box at each stage: no match, but for the last stage (repeated).
    // Slot 1 is box 99 throughout.
    const qp::ActiveState slot0 = k == n ? warm_pattern(int(RowKind::Static), n, 0)
                                         : qp::ActiveState::Inactive;
    REQUIRE(warm->rows[l.row(RowKind::Static, k, 0)] == slot0);
    REQUIRE(warm->rows[l.row(RowKind::Static, k, 1)] == warm_pattern(int(RowKind::Static), from(k), 1));
  }
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < kInputDim; ++i)
      REQUIRE(warm->bounds[l.input_var(k, i)] ==
              warm_pattern(10 + int(VarKind::Input), k + 1 < n ? k + 1 : n - 1, i));
  REQUIRE(warm->bounds[l.slack_var(VarKind::ChanceSlack, 0)] ==
          warm_pattern(10 + int(VarKind::ChanceSlack), 0, 1));
  REQUIRE(warm->bounds[l.slack_var(VarKind::ChanceSlack, 1)] == qp::ActiveState::Inactive);
  REQUIRE(warm->bounds[l.slack_var(VarKind::FovSlack)] == warm_pattern(10 + int(VarKind::FovSlack), 0, 0));
  // Each static block takes the old bound of the block its last stage shifts from.
  for (int k = 1; k <= n; ++k) {
    const int g = l.static_block(k);
    if (k < n && l.static_block(k + 1) == g) continue;  // not the block's last stage
    REQUIRE(warm->bounds[l.slack_var(VarKind::StaticSlack, g)] ==
            warm_pattern(10 + int(VarKind::StaticSlack), 0, l.static_block(from(k))));
  }
}

TEST_CASE("the warm start is cold unless the plan moved one stage on the same horizon", "[plan]") {
  WarmStartFixture f;
  const int ids[] = {7, 9};
  auto warm = std::make_unique<MpcActiveSet>();
  auto all_inactive = [&warm]() {
    for (const auto s : warm->rows)
      if (s != qp::ActiveState::Inactive) return false;
    for (const auto s : warm->bounds)
      if (s != qp::ActiveState::Inactive) return false;
    return true;
  };
  f.warm_start.shift(true, f.layout, ids, *f.problem, warm.get());
  REQUIRE_FALSE(all_inactive());  // the same obstacles: something carries over
  f.warm_start.shift(false, f.layout, ids, *f.problem, warm.get());
  REQUIRE(all_inactive());
  const QpLayout shorter = make_layout(f.params, WarmStartFixture::kStages - 1, 2, 2);
  f.warm_start.shift(true, shorter, ids, *f.problem, warm.get());
  REQUIRE(all_inactive());
  f.warm_start.forget();
  f.warm_start.shift(true, f.layout, ids, *f.problem, warm.get());
  REQUIRE(all_inactive());
}
