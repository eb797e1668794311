#pragma once
// Condensing: the QP of one SQP iteration in the input corrections dU and the slacks, with the
// states eliminated through the sensitivities of linearization.hpp
// (docs/design.md "Decision variables and rows"). Split as RTI needs it: condense() does
// everything that does not need the measured state (preparation); embed_initial_state() adds
// the state's deviation dx0 from the linearisation point and builds the FOV rows from the pose
// (feedback).
//
// Variables z = [du_0 .. du_{N-1} | s_1 .. s_K | s_fov | b_1 .. b_K | st_1 .. st_G]: one chance
// slack per obstacle, one for the FOV and one braking slack per obstacle, each shared by all
// stages (erratum 7: L1 + small quadratic penalty), and with static rows G = min(N,
// kMaxStaticSlacks) static slacks, slack g shared by the g-th block of consecutive stages
// (static_slack_of_stage; at StaticObstacleParams' weights).
// Rows, grouped: chance (stage-major, K per stage), state (horizontal speed polygon, vertical
// speed, then the finite sides of the workspace box, per stage), braking (stage-major, K per
// stage; free rows where braking_constraint.hpp's gate is 0), FOV (5 per stage), static
// (stage-major, MpcProblem::static_faces_per_stage per stage; free rows for the faces a stage
// does not have).
#include <Eigen/Core>

#include "dodge/plan/linearization.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/qp/qp_types.hpp"

namespace dodge::plan {

using MpcQpData = qp::QpData<kMaxQpVars, kMaxQpRows>;
using MpcActiveSet = qp::QpActiveSet<kMaxQpVars, kMaxQpRows>;

struct QpLayout {
  int num_stages = 0;
  int num_obstacles = 0;
  int num_inputs = 0;      // 4N
  int num_vars = 0;        // 4N + K + 1 + num_braking + num_static_slacks
  int slack_obstacle = 0;  // index of s_1
  int slack_fov = 0;
  int slack_braking = 0;   // index of b_1
  int num_braking = 0;     // K with the braking rows enabled, else 0 (no variables, no rows)
  int slack_static = 0;    // index of st_1 (variables only when num_static_faces > 0)
  int num_static_slacks = 0;  // G: min(N, kMaxStaticSlacks) with static rows, else 0
  int num_static_faces = 0;  // static rows per stage (0: none and no slack)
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
};

// The QP's slack variables, from slack_obstacle on: K chance, 1 FOV, K braking, G static.
inline int num_slacks(const QpLayout& layout) { return layout.num_vars - layout.slack_obstacle; }
inline bool has_static_slack(const QpLayout& layout) { return layout.num_static_faces > 0; }
// The variable index of the static slack of stage k (1..N): floor((k - 1) G / N), blocks of
// about N / G consecutive stages.
inline int static_slack_of_stage(const QpLayout& layout, int k) {
  return layout.slack_static + (k - 1) * layout.num_static_slacks / layout.num_stages;
}
// Whether slack s (counted from slack_obstacle) is a static slack.
inline bool is_static_slack(const QpLayout& layout, int s) {
  const int index = layout.slack_obstacle + s;
  return index >= layout.slack_static && index < layout.slack_static + layout.num_static_slacks;
}

// The penalty rho_1 s + rho_2 s^2 of slack s (counted from slack_obstacle).
struct SlackPenalty {
  double l1 = 0.0;
  double quadratic = 0.0;
};
SlackPenalty slack_penalty(const QpLayout& layout, const MpcParams& params, int s);

// The quantity state row s of layout bounds, at state x.
inline double state_row_value(const QpLayout& layout, int s, const StateVector& x) {
  return layout.state_weight[s] * x[layout.state_index[s]] +
         layout.state_weight_b[s] * x[layout.state_index_b[s]];
}

// static_faces_per_stage: MpcProblem::static_faces_per_stage (0 without static obstacles).
QpLayout make_layout(const MpcParams& params, int num_stages, int num_obstacles,
                     int static_faces_per_stage);

struct CondensedQp {
  QpLayout layout;
  MpcQpData qp;  // what the solver gets; embed_initial_state() writes g, l, u and the FOV rows
  // The preparation's values at dx0 = 0 and their derivatives in dx0.
  Eigen::Matrix<double, kMaxQpVars, 1> g_base;
  Eigen::Matrix<double, kMaxQpVars, kStateDim> g_dx0;
  Eigen::Matrix<double, kMaxQpRows, 1> l_base, u_base;
  Eigen::Matrix<double, kMaxQpRows, kStateDim> row_dx0;
  int relaxed_state_rows = 0;  // state rows whose bound embed_initial_state() widened
  // Scratch for the per-stage cost outputs (no allocation: fixed maximum sizes).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kStateDim, kMaxInputVars> y, t;
};

// Preparation: cost (Gauss-Newton), input bounds, chance, state, braking and static rows about lin.
void condense(const MpcProblem& problem, const MpcParams& params, const Linearization& lin,
              CondensedQp* out);

// How embed_initial_state() treats state rows that the free response (dU = 0) violates: a
// disturbance or the estimate's noise can put x0 where no input keeps the first stages within
// the speed or workspace limits, and the QP would be infeasible.
enum class StateBoundRelaxation : unsigned char {
  // Keep problem->state_min / state_max as they are (later SQP iterations of a step).
  Keep,
  // Widen a violated row at stage k only as far as the braking flight from x0 (braking_command
  // of fallback.hpp at every stage) violates it too. The widening shrinks as that flight brakes,
  // so a plan must head back within the limits at least as fast as braking does; it cannot
  // keep, or grow, an excess the estimate's noise started (the ratchet of widening to the free
  // response, where each step's plan rode its widened bound and the next step widened further).
  BrakingEnvelope,
  // Widen a violated row to the free response: always feasible; the fallback when the
  // braking envelope leaves the linearised QP infeasible.
  FreeResponse,
};

// After embed_initial_state(): whether the free response (dU = 0) violates any state row.
bool free_response_violates_state_rows(const CondensedQp& qp);

// Feedback: dx0 = x0 - lin.x[0] (yaw wrapped) shifts the bounds of the rows condense() built;
// the FOV rows from the half-spaces in problem.
// With a relaxation other than Keep, the state bounds start from the layout's true limits and
// the widened ones are written to problem->state_min / state_max (the merit function and later
// SQP iterations of the step use them). braking[0..N] is the braking flight from x0, needed for
// BrakingEnvelope only (nullptr otherwise).
void embed_initial_state(MpcProblem* problem, const Linearization& lin, const StateVector& dx0,
                         StateBoundRelaxation relaxation, const StateVector* braking,
                         CondensedQp* out);

}  // namespace dodge::plan
