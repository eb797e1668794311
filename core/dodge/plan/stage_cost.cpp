#include "dodge/plan/stage_cost.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"

namespace dodge::plan {

LogisticCost logistic_collision_cost(const Vec3& p, const Vec3& p_obstacle, double weight,
                                     double lambda, double radius, double vertical_scale) {
  LogisticCost out;
  Vec3 diff = p - p_obstacle;
  diff.z() *= vertical_scale;  // S (p - p_o)
  const double d = diff.norm();
  const double e = std::exp(lambda * (d - radius));
  if (!std::isfinite(e)) return out;  // far away: J underflows to 0 with zero gradient
  const double j = weight / (1.0 + e);
  out.value = j;
  if (d < 1e-9 || j <= 0.0) return out;
  // dJ/dd = -lambda J (1 - J/Q) (eq. 15 differentiated).
  const double dj_dd = -lambda * j * (1.0 - j / weight);
  out.gradient = (dj_dd / d) * diff;  // d(d)/dp = S^T S (p - p_o) / d
  out.gradient.z() *= vertical_scale;
  out.gauss_newton_hessian = (out.gradient * out.gradient.transpose()) / (2.0 * j);
  return out;
}

double stage_state_cost(const MpcProblem& problem, const MpcParams& params, int k,
                        const StateVector& x, StateGradient* gradient, StateHessian* hessian) {
  const MpcWeights& w = params.weights;
  const int n = problem.num_stages;
  if (gradient) gradient->setZero();
  if (hessian) hessian->setZero();
  double cost = 0.0;
  const Vec3 p = x.segment<3>(kPx);
  // Goal: a small pull on every stage and the terminal cost of eq. 13 at k = N.
  const double w_goal = w.goal_stage / n + (k == n ? w.goal_terminal : 0.0);
  const Vec3 dp = p - problem.goal_w;
  cost += w_goal * dp.squaredNorm();
  if (gradient) gradient->segment<3>(kPx) += 2.0 * w_goal * dp;
  if (hessian) hessian->block<3, 3>(kPx, kPx).diagonal().array() += 2.0 * w_goal;
  if (k == n) {
    const Vec3 v = x.segment<3>(kVx);
    cost += w.velocity_terminal * v.squaredNorm();
    if (gradient) gradient->segment<3>(kVx) += 2.0 * w.velocity_terminal * v;
    if (hessian) hessian->block<3, 3>(kVx, kVx).diagonal().array() += 2.0 * w.velocity_terminal;
  }
  // Yaw toward psi_bar, compared after wrapping (eq. 17, erratum 4).
  const double dpsi = angle_difference(x[kPsi], problem.psi_bar[k]);
  cost += w.yaw * dpsi * dpsi;
  if (gradient) (*gradient)[kPsi] += 2.0 * w.yaw * dpsi;
  if (hessian) (*hessian)(kPsi, kPsi) += 2.0 * w.yaw;
  // Logistic collision potential per obstacle (eq. 15).
  for (int o = 0; o < problem.num_obstacles; ++o) {
    const MpcObstacleStages& ob = problem.obstacles[o];
    const LogisticCost c = logistic_collision_cost(p, ob.p_w[k], w.collision, w.collision_lambda,
                                                   ob.logistic_radius_m,
                                                   ob.logistic_vertical_scale);
    cost += c.value;
    if (gradient) gradient->segment<3>(kPx) += c.gradient;
    if (hessian) hessian->block<3, 3>(kPx, kPx) += c.gauss_newton_hessian;
  }
  return cost;
}

InputVector input_weights(const MpcWeights& w) {
  return InputVector(w.input_tilt, w.input_tilt, w.input_vz, w.input_yaw_rate);
}

InputVector input_rate_weights(const MpcWeights& w) {
  return InputVector(w.rate_tilt, w.rate_tilt, w.rate_vz, w.rate_yaw_rate);
}

double mpc_objective(const MpcProblem& problem, const MpcParams& params, const StateVector* x,
                     const InputVector* u, const double* slacks, int num_slacks) {
  const InputVector qu = input_weights(params.weights);
  const InputVector qr = input_rate_weights(params.weights);
  double cost = 0.0;
  for (int k = 0; k < problem.num_stages; ++k) {
    const InputVector prev = k == 0 ? problem.u_prev : u[k - 1];
    const InputVector du = u[k] - prev;
    cost += (qu.array() * u[k].array().square()).sum() + (qr.array() * du.array().square()).sum();
    cost += stage_state_cost(problem, params, k + 1, x[k + 1], nullptr, nullptr);
  }
  for (int i = 0; i < num_slacks; ++i)
    cost += params.weights.slack_l1 * slacks[i] +
            params.weights.slack_quadratic * slacks[i] * slacks[i];
  return cost;
}

double mpc_objective(const MpcProblem& problem, const MpcParams& params, const StateVector* x,
                     const InputVector* u, const double* slacks, int num_slacks,
                     const double* static_slacks, int num_static_slacks) {
  const StaticObstacleParams& st = params.static_obstacles;
  double cost = mpc_objective(problem, params, x, u, slacks, num_slacks);
  for (int g = 0; g < num_static_slacks; ++g)
    cost += st.slack_l1 * static_slacks[g] + st.slack_quadratic * static_slacks[g] * static_slacks[g];
  return cost;
}

}  // namespace dodge::plan
