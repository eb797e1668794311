#pragma once
// Condensing: the QP of one SQP iteration in the input corrections dU and the slacks, with the
// states eliminated through the sensitivities of linearization.hpp
// (docs/design.md "Decision variables and rows"). Split as RTI needs it: condense() does
// everything that does not need the measured state (preparation); embed_initial_state() adds
// the state's deviation dx0 from the linearisation point and builds the FOV rows from the pose
// (feedback).
//
// The variables and rows, and where each sits: qp_layout.hpp. The chance, FOV and braking slacks
// are penalised L1 + small quadratic (erratum 7), the static slack at StaticObstacleParams'
// weights. Braking rows are free where braking_constraint.hpp's gate is 0, static rows where a
// stage has fewer faces than MpcProblem::static_faces_per_stage.
#include <Eigen/Core>

#include "dodge/plan/linearization.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/plan/qp_layout.hpp"
#include "dodge/qp/qp_types.hpp"

namespace dodge::plan {

using MpcQpData = qp::QpData<kMaxQpVars, kMaxQpRows>;
using MpcActiveSet = qp::QpActiveSet<kMaxQpVars, kMaxQpRows>;

// The penalty rho_1 s + rho_2 s^2 of slack s (counted from slack_obstacle).
struct SlackPenalty {
  double l1 = 0.0;
  double quadratic = 0.0;
};
SlackPenalty slack_penalty(const QpLayout& layout, const MpcParams& params, int s);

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
