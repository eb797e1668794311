#include "dodge/plan/merit.hpp"

#include <cmath>

#include "dodge/plan/braking_constraint.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/fov.hpp"
#include "dodge/plan/static_constraint.hpp"
#include "dodge/plan/stage_cost.hpp"

namespace dodge::plan {

double layout_objective(const MpcProblem& problem, const MpcParams& params,
                        const QpLayout& layout, const StateVector* x, const InputVector* u,
                        const double* slacks) {
  if (!layout.has_static_slack())
    return mpc_objective(problem, params, x, u, slacks, layout.num_slacks());
  const int static_index = layout.slack_slot(VarKind::StaticSlack, 0);
  return mpc_objective(problem, params, x, u, slacks, static_index, slacks + static_index,
                       layout.num_static_slacks);
}

MeritValue evaluate_merit(const MpcProblem& problem, const MpcParams& params,
                          const QpLayout& layout, const StateVector* x, const InputVector* u,
                          double state_penalty) {
  MeritValue out;
  const int n = layout.num_stages;
  const int slack_count = layout.num_slacks();
  const double decel = braking_deceleration(params);
  for (int s = 0; s < slack_count; ++s) out.slacks[s] = 0.0;
  for (int k = 1; k <= n; ++k) {
    const Vec3 p = x[k].segment<3>(kPx);
    // Shared slacks (erratum 7): each must cover its rows' worst stage.
    for (int o = 0; o < layout.num_obstacles; ++o) {
      const MpcObstacleStages& ob = problem.obstacles[o];
      const double g = evaluate_chance_constraint(p, ob.p_w[k], ob.sqrt_shape[k],
                                                  problem.sigma_mav[k] + ob.sigma_p_w[k],
                                                  problem.chance_c)
                           .g;
      double& chance = out.slacks[layout.slack_slot(VarKind::ChanceSlack, o)];
      chance = std::fmax(chance, -g);
      if (layout.num_braking == 0 || !ob.braking) continue;
      const BrakingConstraintValue bc = evaluate_braking_constraint(
          p, x[k].segment<3>(kVx), ob.p_w[k], ob.v_w, ob.sqrt_shape[k], params.braking, decel);
      if (bc.gate > 0.0) {
        double& b = out.slacks[layout.slack_slot(VarKind::BrakingSlack, o)];
        b = std::fmax(b, -bc.h);
      }
    }
    if (layout.has_static_slack()) {
      double& st = out.slacks[layout.slack_slot(VarKind::StaticSlack, layout.static_block(k))];
      st = std::fmax(st, -static_faces_margin(problem.static_faces[k], p, FaceSet::Mapped));
      double& f = out.slacks[layout.slack_slot(VarKind::FovSlack)];
      f = std::fmax(f, -static_faces_margin(problem.static_faces[k], p, FaceSet::Unknown));
    }
    if (problem.fov_enabled) {
      double& f = out.slacks[layout.slack_slot(VarKind::FovSlack)];
      f = std::fmax(f, -fov_margin(problem.fov, p));
    }
    for (int s = 0; s < layout.state_rows_per_stage; ++s) {
      const double v = state_row_value(layout, s, x[k]);
      out.state_violation += std::fmax(0.0, problem.state_min[k][s] - v) +
                             std::fmax(0.0, v - problem.state_max[k][s]);
    }
  }
  out.objective = layout_objective(problem, params, layout, x, u, out.slacks);
  out.merit = out.objective + state_penalty * out.state_violation;
  return out;
}

}  // namespace dodge::plan
