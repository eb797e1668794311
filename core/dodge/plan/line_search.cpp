#include "dodge/plan/line_search.hpp"

#include <cmath>

#include "dodge/plan/fallback.hpp"
#include "dodge/plan/merit.hpp"

namespace dodge::plan {

namespace {
constexpr int kMaxBacktracks = 30;
constexpr double kArmijo = 1e-4;
constexpr double kBacktrackFactor = 0.5;
constexpr double kRoundOff = 1e-13;  // merit changes below this (relative) are noise
}  // namespace

bool MeritLineSearch::search(const MpcProblem& problem, const MpcParams& params,
                             const CondensedQp& cqp, const MpcQpSolution& solution,
                             const Linearization& lin, double t0_s, const StateVector& x0,
                             bool first, MpcPlan* iterate, double* slacks) {
  const QpLayout& layout = cqp.layout;
  const int n = layout.num_stages;
  const auto& z = solution.x;
  if (first) {  // the current iterate: the linearisation's inputs flown from the state
    for (int k = 0; k < n; ++k) iterate->u[k] = lin.u[k];
    fly_plan(params, n, t0_s, x0, iterate);
  }
  // nu above the state rows' multipliers makes the QP step a descent direction of M.
  for (int r = layout.rows_begin(RowKind::State); r < layout.rows_end(RowKind::State); ++r)
    penalty_ = std::fmax(penalty_, 2.0 * std::fabs(solution.y_rows(r)));
  const MeritValue now = evaluate_merit(problem, params, layout, iterate->x, iterate->u, penalty_);
  // Directional derivative of M: the QP's gradient along dU, the slack cost's along s_qp - s*,
  // and -nu V (the linearised state rows hold after the step).
  double slope = -penalty_ * now.state_violation;
  for (int i = 0; i < layout.num_inputs; ++i) slope += cqp.qp.g(i) * z(i);
  for (int s = 0; s < layout.num_slacks(); ++s) {
    const SlackPenalty penalty = slack_penalty(layout, params, s);
    slope += (penalty.l1 + 2.0 * penalty.quadratic * now.slacks[s]) *
             (std::fmax(0.0, z(layout.slot_var(s))) - now.slacks[s]);
  }
  double alpha = 1.0;
  for (int t = 0; t < kMaxBacktracks; ++t, alpha *= kBacktrackFactor) {
    for (int k = 0; k < n; ++k)
      trial_.u[k] = clamp_command(
          lin.u[k] + alpha * z.segment<kInputDim>(layout.input_var(k, 0)), params.limits);
    fly_plan(params, n, t0_s, x0, &trial_);
    const MeritValue m = evaluate_merit(problem, params, layout, trial_.x, trial_.u, penalty_);
    if (m.merit <= now.merit + kArmijo * alpha * slope + kRoundOff * (1.0 + std::fabs(now.merit))) {
      *iterate = trial_;
      for (int s = 0; s < layout.num_slacks(); ++s) slacks[s] = m.slacks[s];
      step_length_ = alpha;
      return true;
    }
  }
  if (!first) return false;
  for (int k = 0; k < n; ++k)
    iterate->u[k] =
        clamp_command(lin.u[k] + z.segment<kInputDim>(layout.input_var(k, 0)), params.limits);
  fly_plan(params, n, t0_s, x0, iterate);
  const MeritValue full = evaluate_merit(problem, params, layout, iterate->x, iterate->u, penalty_);
  for (int s = 0; s < layout.num_slacks(); ++s) slacks[s] = full.slacks[s];
  step_length_ = 1.0;
  return true;
}

}  // namespace dodge::plan
