#pragma once
// The cost of eqs. 13-15 and 17 plus input-rate and slack terms, evaluated exactly (objective,
// gradient) and with its Gauss-Newton Hessian (so the QP stays convex):
//   J = sum_k [ w_gs/N |p_k - p_g|^2 + w_psi wrap(psi_k - psi_bar_k)^2 + sum_o J_o(p_k) ]
//     + w_gt |p_N - p_g|^2 + w_vt |v_N|^2 + sum_k u_k^T Q_u u_k + (u_k - u_{k-1})^T Q_r (...)
//     + sum_slack (rho_1 s + rho_2 s^2).
#include "dodge/plan/mpc_problem.hpp"

namespace dodge::plan {

using StateGradient = Eigen::Matrix<double, kStateDim, 1>;
using StateHessian = Eigen::Matrix<double, kStateDim, kStateDim>;

// Logistic potential of eq. 15, J = Q / (1 + exp(lambda (d - r_o))), d = |S (p - p_o)| with
// S = diag(1, 1, vertical_scale) (1: the paper's Euclidean distance), with its gradient in p
// and the Gauss-Newton Hessian of J = rho^2: grad grad^T / (2 J).
struct LogisticCost {
  double value = 0.0;
  Vec3 gradient = Vec3::Zero();
  Mat3 gauss_newton_hessian = Mat3::Zero();
};
LogisticCost logistic_collision_cost(const Vec3& p, const Vec3& p_obstacle, double weight,
                                     double lambda, double radius, double vertical_scale = 1.0);

// State cost at stage k (1..N) of state x: value, exact gradient, Gauss-Newton Hessian
// (positive semi-definite). gradient / hessian may be null.
double stage_state_cost(const MpcProblem& problem, const MpcParams& params, int k,
                        const StateVector& x, StateGradient* gradient, StateHessian* hessian);

// Diagonals of Q_u and Q_r.
InputVector input_weights(const MpcWeights& w);
InputVector input_rate_weights(const MpcWeights& w);

// The whole objective along a trajectory x[0..N] with inputs u[0..N-1] and slacks (the chance,
// FOV and braking slacks, at MpcWeights' slack weights).
double mpc_objective(const MpcProblem& problem, const MpcParams& params, const StateVector* x,
                     const InputVector* u, const double* slacks, int num_slacks);
// The same plus the static obstacles' slacks at StaticObstacleParams' weights.
double mpc_objective(const MpcProblem& problem, const MpcParams& params, const StateVector* x,
                     const InputVector* u, const double* slacks, int num_slacks,
                     const double* static_slacks, int num_static_slacks);

}  // namespace dodge::plan
