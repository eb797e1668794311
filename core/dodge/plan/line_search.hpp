#pragma once
// The line search of the iterated (converge-mode) SQP: Armijo backtracking on the merit M of
// merit.hpp along the QP step (dU, s_qp - s*), with the penalty nu raised above the state rows'
// multipliers so that the QP step is a descent direction of M (the globalisation module of
// acados' ocp_nlp_globalization_merit_backtracking, in one class).
#include "dodge/plan/condensing.hpp"
#include "dodge/plan/linearization.hpp"
#include "dodge/plan/mpc_plan.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/qp/qp_types.hpp"

namespace dodge::plan {

using MpcQpSolution = qp::QpSolution<kMaxQpVars, kMaxQpRows>;

class MeritLineSearch {
 public:
  // At the start of a step: nu starts there and does not decrease within the step.
  void start_step(double penalty) { penalty_ = penalty; }

  // Along the step solution.x of the QP cqp (linearised about lin), from the iterate: on the
  // first SQP iteration of a step the iterate is lin's inputs flown from x0 (written here),
  // later the last accepted one. True: *iterate and slacks[0..num_slacks) hold the accepted
  // point and step_length() its alpha. False when no trial decreases M enough: the iterate
  // stays (a later iteration); the first iteration, whose QP is linearised about the shifted
  // plan rather than the iterate, then takes the full step (alpha = 1) and returns true.
  bool search(const MpcProblem& problem, const MpcParams& params, const CondensedQp& cqp,
              const MpcQpSolution& solution, const Linearization& lin, double t0_s,
              const StateVector& x0, bool first, MpcPlan* iterate, double* slacks);

  double penalty() const { return penalty_; }      // nu of the last search
  double step_length() const { return step_length_; }

 private:
  MpcPlan trial_;
  double penalty_ = 0.0;
  double step_length_ = 1.0;
};

}  // namespace dodge::plan
