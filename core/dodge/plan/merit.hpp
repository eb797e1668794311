#pragma once
// The exact-penalty merit of the NLP one MPC step solves, for the line search of the iterated
// (converge-mode) SQP. At inputs U with roll-out x(U):
//   M(U) = J(x, U, s*(U)) + nu · V(x)
// J is the objective of stage_cost.hpp, s*(U) the smallest slacks that make the chance rows
// (eq. 12, erratum 3), the FOV rows (eq. 16) and the braking rows (braking_constraint.hpp,
// gate evaluated at x) hold on x — the L1 slack penalty of erratum 7
// is then an exact penalty of those rows; the static slack, that of the static faces
// (static_constraint.hpp) at its own weights — and V the summed violation of the hard state rows
// (speed polygon, vertical speed, workspace box) against the step's bounds. Input bounds are
// not penalised: the iterates are clamped to them.
#include "dodge/plan/condensing.hpp"
#include "dodge/plan/mpc_problem.hpp"

namespace dodge::plan {

struct MeritValue {
  double merit = 0.0;            // J + nu V
  double objective = 0.0;        // J at the smallest slacks
  double state_violation = 0.0;  // V, summed over stages and state rows
  // s*: one per obstacle, the FOV slack, one braking per obstacle, the static slack (QpLayout order)
  double slacks[kMaxSlacks] = {};
};

// mpc_objective (stage_cost.hpp) at the layout's slacks[0..layout.num_slacks()), each at its own
// weights (slack_penalty of condensing.hpp).
double layout_objective(const MpcProblem& problem, const MpcParams& params,
                        const QpLayout& layout, const StateVector* x, const InputVector* u,
                        const double* slacks);

// x[0..N], u[0..N-1] along the roll-out; state_penalty = nu.
MeritValue evaluate_merit(const MpcProblem& problem, const MpcParams& params,
                          const QpLayout& layout, const StateVector* x, const InputVector* u,
                          double state_penalty);

}  // namespace dodge::plan
