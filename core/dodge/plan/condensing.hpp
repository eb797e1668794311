#pragma once
// Condensing: the QP of one SQP iteration in the input corrections dU and the slacks, with the
// states eliminated through the sensitivities of linearization.hpp (DESIGN.md "MPC formulation
// notes"). Split as RTI needs it: condense() does everything that does not need the measured
// state (preparation); embed_initial_state() adds the state's deviation dx0 from the
// linearisation point and builds the FOV rows from the pose (feedback).
//
// Variables z = [du_0 .. du_{N-1} | s_1 .. s_K | s_fov]: one slack per obstacle and one for the
// FOV, each shared by all stages (erratum 7: L1 + small quadratic penalty).
// Rows, grouped: chance (stage-major, K per stage), state (velocity, then the finite sides of the
// workspace box, per stage), FOV (5 per stage).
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
  int num_vars = 0;        // 4N + K + 1
  int slack_obstacle = 0;  // index of s_1
  int slack_fov = 0;
  int chance_row = 0, state_row = 0, fov_row = 0, num_rows = 0;
  int state_rows_per_stage = 0;
  int state_index[kStateRowsPerStage] = {};  // which state each state row bounds
  double state_min[kStateRowsPerStage] = {};
  double state_max[kStateRowsPerStage] = {};
};

QpLayout make_layout(const MpcParams& params, int num_stages, int num_obstacles);

struct CondensedQp {
  QpLayout layout;
  MpcQpData qp;  // what the solver gets; embed_initial_state() writes g, l, u and the FOV rows
  // The preparation's values at dx0 = 0 and their derivatives in dx0.
  Eigen::Matrix<double, kMaxQpVars, 1> g_base;
  Eigen::Matrix<double, kMaxQpVars, kStateDim> g_dx0;
  Eigen::Matrix<double, kMaxQpRows, 1> l_base, u_base;
  Eigen::Matrix<double, kMaxQpRows, kStateDim> row_dx0;
  int relaxed_state_rows = 0;  // state rows whose bound was widened to the free response
  // Scratch for the per-stage cost outputs (no allocation: fixed maximum sizes).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kStateDim, kMaxInputVars> y, t;
};

// Preparation: cost (Gauss-Newton), input bounds, chance and state rows about lin.
void condense(const MpcProblem& problem, const MpcParams& params, const Linearization& lin,
              CondensedQp* out);

// Feedback: dx0 = x0 - lin.x[0] (yaw wrapped); the FOV rows from the half-spaces in problem.
// With relax_state_bounds, state rows that the free response (dU = 0) already violates are
// widened to it in problem->state_min / state_max, so the QP is always feasible (the chance
// and FOV rows have slacks); later SQP iterations of the step keep those bounds.
void embed_initial_state(MpcProblem* problem, const Linearization& lin, const StateVector& dx0,
                         bool relax_state_bounds, CondensedQp* out);

}  // namespace dodge::plan
