#include "dodge/plan/mpc_diagnostics.hpp"

#include <cmath>

#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/fov.hpp"
#include "dodge/plan/merit.hpp"
#include "dodge/plan/static_constraint.hpp"

namespace dodge::plan {

int count_static_faces(const MpcProblem& problem) {
  int count = 0;
  for (int k = 1; k <= problem.num_stages; ++k) count += problem.static_faces[k].count;
  return count;
}

bool inside_any_obstacle(const MpcProblem& problem, const Vec3& p_w) {
  bool inside = false;
  for (int o = 0; o < problem.num_obstacles; ++o) {
    const MpcObstacleStages& ob = problem.obstacles[o];
    if ((ob.sqrt_shape[0] * (p_w - ob.p_w[0])).norm() < 1.0) inside = true;
  }
  return inside;
}

void report_plan(const MpcProblem& problem, const MpcParams& params, const QpLayout& layout,
                 const MpcPlan& plan, const double* slacks, MpcInfo* info) {
  const int n = layout.num_stages;
  info->objective = layout_objective(problem, params, layout, plan.x, plan.u, slacks);
  info->max_obstacle_slack = 0.0;
  for (int o = 0; o < layout.num_obstacles; ++o)
    info->max_obstacle_slack =
        std::fmax(info->max_obstacle_slack, slacks[layout.slack_slot(VarKind::ChanceSlack, o)]);
  info->fov_slack = slacks[layout.slack_slot(VarKind::FovSlack)];
  info->max_braking_slack = 0.0;
  for (int o = 0; o < layout.num_braking; ++o)
    info->max_braking_slack =
        std::fmax(info->max_braking_slack, slacks[layout.slack_slot(VarKind::BrakingSlack, o)]);
  info->static_slack = 0.0;
  for (int g = 0; g < layout.num_static_slacks; ++g)
    info->static_slack =
        std::fmax(info->static_slack, slacks[layout.slack_slot(VarKind::StaticSlack, g)]);
  // Margins of the nonlinear constraints along the plan actually returned.
  double chance = INFINITY, fov = INFINITY, statics = INFINITY, state_violation = 0.0;
  for (int k = 1; k <= n; ++k) {
    const Vec3 p = plan.x[k].segment<3>(kPx);
    for (int o = 0; o < layout.num_obstacles; ++o) {
      const MpcObstacleStages& ob = problem.obstacles[o];
      chance = std::fmin(chance, evaluate_chance_constraint(p, ob.p_w[k], ob.sqrt_shape[k],
                                                            problem.sigma_mav[k] + ob.sigma_p_w[k],
                                                            problem.chance_c)
                                     .g);
    }
    if (problem.fov_enabled) fov = std::fmin(fov, fov_margin(problem.fov, p));
    statics = std::fmin(statics, static_faces_margin(problem.static_faces[k], p, FaceSet::Mapped));
    for (int s = 0; s < layout.state_rows_per_stage; ++s) {
      // Against the true limits, not the relaxed ones: a relaxation shows here.
      const double v = state_row_value(layout, s, plan.x[k]);
      state_violation = std::fmax(state_violation, std::fmax(layout.state_min[s] - v,
                                                             v - layout.state_max[s]));
    }
  }
  info->min_chance_margin = layout.num_obstacles > 0 ? chance : INFINITY;
  info->min_fov_margin = fov;
  info->min_static_margin = statics;
  info->max_state_violation = state_violation;
}

}  // namespace dodge::plan
