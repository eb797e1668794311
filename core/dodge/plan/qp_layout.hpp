#pragma once
// QpLayout: where each variable and each row of the condensed QP (condensing.hpp) sits. It is
// the one owner of those indices: condensing, the initial-state embedding, the warm start, the
// merit and the diagnostics ask it rather than computing offsets themselves
// (docs/design.md "Decision variables and rows").
//
// Variables z = [du_0 .. du_{N-1} | s_1 .. s_K | s_fov | b_1 .. b_K | st_1 .. st_G]: the input
// corrections, stage-major; one chance slack per obstacle, one FOV slack and one braking slack
// per obstacle (with the braking rows only), each shared by all stages (erratum 7); with static
// rows G = min(N, kMaxStaticSlacks) static slacks, block g shared by the g-th block of about
// N / G consecutive stages (static_block): one slack for all stages would let the whole plan
// run into a wall by as much as its worst stage must.
// Rows, in blocks: chance, state, braking, FOV, static; inside a block stage-major, stages
// k = 1..N (the state x_k the row constrains), then the item (obstacle, state row, FOV plane or
// face slot). A family that is off has an empty block.
#include "dodge/plan/mpc_params.hpp"

namespace dodge::plan {

// The row families, in the order of their blocks.
enum class RowKind : unsigned char { Chance, State, Braking, Fov, Static };
inline constexpr RowKind kRowKinds[] = {RowKind::Chance, RowKind::State, RowKind::Braking,
                                        RowKind::Fov, RowKind::Static};
// The variable families, in the order of their blocks.
enum class VarKind : unsigned char { Input, ChanceSlack, FovSlack, BrakingSlack, StaticSlack };

// A row by what it constrains. stage: 1..N. item: the obstacle (Chance, Braking), the state row
// (State: QpLayout::state_index), the plane (Fov) or the face slot (Static).
struct RowIndex {
  RowKind kind = RowKind::Chance;
  int stage = 0;
  int item = 0;
};

// A variable by what it is. Input: stage 0..N-1 (u_k) and item the input component. Slacks:
// stage 0, item the obstacle (ChanceSlack, BrakingSlack), the block (StaticSlack) or 0
// (FovSlack).
struct VarIndex {
  VarKind kind = VarKind::Input;
  int stage = 0;
  int item = 0;
};

struct QpLayout {
  int num_stages = 0;
  int num_obstacles = 0;
  int num_inputs = 0;      // 4N
  int num_vars = 0;        // 4N + K + 1 + num_braking + num_static_slacks
  int slack_obstacle = 0;  // index of s_1: the first slack
  int slack_fov = 0;
  int slack_braking = 0;   // index of b_1
  int num_braking = 0;     // K with the braking rows enabled, else 0 (no variables, no rows)
  int slack_static = 0;    // index of st_1 (variables only when num_static_faces > 0)
  int num_static_slacks = 0;  // G: min(N, kMaxStaticSlacks) with static rows, else 0
  int num_static_faces = 0;  // static rows per stage (0: none and no slack)
  int num_fov_planes = 0;    // FOV rows per stage (kNumFovPlanes with the FOV rows, else 0)
  // First row of each block.
  int chance_row = 0, state_row = 0, braking_row = 0, fov_row = 0, static_row = 0, num_rows = 0;
  int state_rows_per_stage = 0;
  // State row s bounds state_weight[s] · x[state_index[s]] + state_weight_b[s] · x[state_index_b[s]]
  // (the second term only in the horizontal speed rows; weight 0 elsewhere).
  int state_index[kStateRowsPerStage] = {};
  double state_weight[kStateRowsPerStage] = {};
  int state_index_b[kStateRowsPerStage] = {};
  double state_weight_b[kStateRowsPerStage] = {};
  double state_min[kStateRowsPerStage] = {};
  double state_max[kStateRowsPerStage] = {};

  // --- rows
  int rows_per_stage(RowKind kind) const {
    switch (kind) {
      case RowKind::Chance: return num_obstacles;
      case RowKind::State: return state_rows_per_stage;
      case RowKind::Braking: return num_braking;
      case RowKind::Fov: return num_fov_planes;
      case RowKind::Static: return num_static_faces;
    }
    return 0;
  }
  int rows_begin(RowKind kind) const {
    switch (kind) {
      case RowKind::Chance: return chance_row;
      case RowKind::State: return state_row;
      case RowKind::Braking: return braking_row;
      case RowKind::Fov: return fov_row;
      case RowKind::Static: return static_row;
    }
    return num_rows;
  }
  int rows_end(RowKind kind) const { return rows_begin(kind) + rows_per_stage(kind) * num_stages; }
  bool has_rows(RowKind kind) const { return rows_per_stage(kind) > 0; }
  // The row of item at stage k (1..N).
  int row(RowKind kind, int k, int item) const {
    return rows_begin(kind) + (k - 1) * rows_per_stage(kind) + item;
  }
  // The inverse of row(): r in [0, num_rows).
  RowIndex decode_row(int r) const;

  // --- variables
  int input_var(int k, int i) const { return kInputDim * k + i; }  // du_k[i], k = 0..N-1
  // The columns of du_0 .. du_{k-1}: the inputs that x_k depends on.
  int inputs_before(int k) const { return kInputDim * k; }
  // The static slack block of stage k (1..N): floor((k - 1) G / N).
  int static_block(int k) const { return (k - 1) * num_static_slacks / num_stages; }
  // A slack's variable; item: the obstacle for ChanceSlack and BrakingSlack, the block for
  // StaticSlack.
  int slack_var(VarKind kind, int item = 0) const {
    switch (kind) {
      case VarKind::ChanceSlack: return slack_obstacle + item;
      case VarKind::FovSlack: return slack_fov;
      case VarKind::BrakingSlack: return slack_braking + item;
      case VarKind::StaticSlack: return slack_static + item;
      case VarKind::Input: break;
    }
    return num_vars;
  }
  // A slack's position among the slacks (the arrays of merit.hpp and the MPC's iterate).
  int slack_slot(VarKind kind, int item = 0) const { return slack_var(kind, item) - slack_obstacle; }
  int slot_var(int slot) const { return slack_obstacle + slot; }  // the inverse of slack_slot()
  int num_slacks() const { return num_vars - slack_obstacle; }
  bool has_static_slack() const { return num_static_faces > 0; }
  // The inverse of input_var() and slack_var(): c in [0, num_vars).
  VarIndex decode_var(int c) const;
};

// The quantity state row s of layout bounds, at state x.
inline double state_row_value(const QpLayout& layout, int s, const StateVector& x) {
  return layout.state_weight[s] * x[layout.state_index[s]] +
         layout.state_weight_b[s] * x[layout.state_index_b[s]];
}

// static_faces_per_stage: MpcProblem::static_faces_per_stage (0 without static obstacles).
QpLayout make_layout(const MpcParams& params, int num_stages, int num_obstacles,
                     int static_faces_per_stage);

}  // namespace dodge::plan
