// QpLayout (qp_layout.hpp): every row and variable index decodes to what it was built from and
// back, the blocks tile the QP without gaps or overlaps, and a family that is off has no rows.
// The capacities of mpc_dims.hpp are the largest layout of the build's families.
#include <catch2/catch.hpp>
#include <algorithm>
#include <memory>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/qp_layout.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {

struct LayoutCase {
  int stages, obstacles, static_faces;
  bool braking, fov;
};

QpLayout layout_for(const LayoutCase& c) {
  MpcParams p;
  p.braking.enabled = c.braking;
  p.fov.enabled = c.fov;
  return make_layout(p, c.stages, c.obstacles, c.static_faces);
}

const LayoutCase kCases[] = {
    {25, 2, 0, false, true},  {25, 8, 6, true, true},  {12, 0, 3, true, false},
    {1, 1, 1, false, false},  {kMaxHorizon, kMaxMpcObstacles, kMaxStaticFacesPerStage, true, true},
};
}  // namespace

TEST_CASE("every QP row decodes to its kind, stage and item and back", "[plan]") {
  for (const LayoutCase& c : kCases) {
    const QpLayout l = layout_for(c);
    CAPTURE(c.stages, c.obstacles, c.static_faces, c.braking, c.fov);
    int counted = 0;
    for (RowKind kind : kRowKinds) {
      REQUIRE(l.rows_end(kind) - l.rows_begin(kind) == l.rows_per_stage(kind) * c.stages);
      counted += l.rows_end(kind) - l.rows_begin(kind);
      for (int k = 1; k <= c.stages; ++k)
        for (int item = 0; item < l.rows_per_stage(kind); ++item) {
          const int r = l.row(kind, k, item);
          REQUIRE(r >= 0);
          REQUIRE(r < l.num_rows);
          const RowIndex back = l.decode_row(r);
          REQUIRE(back.kind == kind);
          REQUIRE(back.stage == k);
          REQUIRE(back.item == item);
        }
    }
    REQUIRE(counted == l.num_rows);  // with the round trip: the blocks tile [0, num_rows)
    for (int r = 0; r < l.num_rows; ++r) {
      const RowIndex index = l.decode_row(r);
      REQUIRE(index.stage >= 1);
      REQUIRE(l.row(index.kind, index.stage, index.item) == r);
    }
    REQUIRE(l.decode_row(l.num_rows).stage == -1);
  }
}

TEST_CASE("every QP variable decodes to its kind, stage and item and back", "[plan]") {
  for (const LayoutCase& c : kCases) {
    const QpLayout l = layout_for(c);
    CAPTURE(c.stages, c.obstacles, c.static_faces, c.braking, c.fov);
    for (int c_var = 0; c_var < l.num_vars; ++c_var) {
      const VarIndex v = l.decode_var(c_var);
      if (v.kind == VarKind::Input) {
        REQUIRE(v.stage < c.stages);
        REQUIRE(l.input_var(v.stage, v.item) == c_var);
      } else {
        REQUIRE(l.slack_var(v.kind, v.item) == c_var);
        REQUIRE(l.slot_var(l.slack_slot(v.kind, v.item)) == c_var);
      }
    }
    int slacks = 0;
    for (int c_var = 0; c_var < l.num_vars; ++c_var)
      slacks += l.decode_var(c_var).kind != VarKind::Input;
    REQUIRE(slacks == l.num_slacks());
    const bool braking = c.braking && kMpcDims.braking_rows;  // none in a build without them
    const int static_slacks = c.static_faces > 0 ? std::min(c.stages, kMaxStaticSlacks) : 0;
    REQUIRE(l.num_slacks() == c.obstacles + 1 + (braking ? c.obstacles : 0) + static_slacks);
    for (int g = 0; g < static_slacks; ++g)
      REQUIRE(l.decode_var(l.slack_var(VarKind::StaticSlack, g)).item == g);
    // Every stage's block is one of them, in order, each block non-empty.
    for (int k = 1; k <= c.stages && static_slacks > 0; ++k) {
      REQUIRE(l.static_block(k) >= 0);
      REQUIRE(l.static_block(k) < static_slacks);
      if (k > 1) REQUIRE(l.static_block(k) - l.static_block(k - 1) <= 1);
    }
    if (static_slacks > 0) REQUIRE(l.static_block(c.stages) == static_slacks - 1);
    for (int o = 0; o < c.obstacles; ++o) {
      REQUIRE(l.decode_var(l.slack_var(VarKind::ChanceSlack, o)).item == o);
      if (braking) REQUIRE(l.decode_var(l.slack_var(VarKind::BrakingSlack, o)).item == o);
    }
  }
}

TEST_CASE("a constraint family that is off has no rows and no slack", "[plan]") {
  const QpLayout l = layout_for({25, 3, 0, false, false});
  REQUIRE_FALSE(l.has_rows(RowKind::Braking));
  REQUIRE_FALSE(l.has_rows(RowKind::Fov));
  REQUIRE_FALSE(l.has_rows(RowKind::Static));
  REQUIRE_FALSE(l.has_static_slack());
  REQUIRE(l.num_rows == (3 + l.state_rows_per_stage) * 25);
  REQUIRE(l.num_vars == kInputDim * 25 + 3 + 1);
}

TEST_CASE("the QP's capacities are the largest layout the build's families make", "[plan]") {
  MpcParams p;
  p.braking.enabled = kMpcDims.braking_rows;
  p.fov.enabled = true;
  p.workspace.min_w = Vec3(-5.0, -5.0, 0.3);  // every side a wall: all state rows
  p.workspace.max_w = Vec3(5.0, 5.0, 3.0);
  const QpLayout l = make_layout(p, kMaxHorizon, kMaxMpcObstacles, kMaxStaticFacesPerStage);
  REQUIRE(l.state_rows_per_stage == kStateRowsPerStage);
  REQUIRE(l.num_rows == kMaxQpRows);
  REQUIRE(l.num_vars == kMaxQpVars);
  REQUIRE(l.num_slacks() == kMaxSlacks);
  REQUIRE(l.has_rows(RowKind::Braking) == kMpcDims.braking_rows);
}

TEST_CASE("parameters that enable rows the build does not have are rejected", "[plan]") {
  MpcParams p;
  p.braking.enabled = true;
  const Status expected = kMpcDims.braking_rows ? Status::Ok : Status::InvalidInput;
  REQUIRE(validate_dims(p) == expected);
  auto mpc = std::make_unique<CcMpc>(p);
  REQUIRE(mpc->init_status() == expected);
  // Without the rows a layout asked for them has none, so it never exceeds the capacities.
  const QpLayout l = make_layout(p, kMaxHorizon, kMaxMpcObstacles, kMaxStaticFacesPerStage);
  REQUIRE(l.has_rows(RowKind::Braking) == kMpcDims.braking_rows);
  REQUIRE(l.num_rows <= kMaxQpRows);
  REQUIRE(l.num_vars <= kMaxQpVars);
}
