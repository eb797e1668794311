// MpcLikeScenario::build, compiled once (it was instantiated in every test and benchmark file
// that builds MPC-shaped QPs).
#include "mpc_like_qp.hpp"

namespace dodge::qp::bench {

void MpcLikeScenario::build(MpcQpDataType& d) const {
  static_assert(plan::kMaxQpVars >= kMpcN && plan::kMaxQpRows >= kMpcM,
                "MPC-like QP needs n >= 107, m >= 400");
  constexpr int nu = kMpcStages * kMpcInputs;
  d.n = kMpcN;
  d.m = kMpcM;
  d.H.setZero();
  d.C.setZero();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(kMpcN, kMpcN);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(kMpcN);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(kMpcStates, nu);  // dx_k / dU
  Eigen::Matrix<double, kMpcStates, 1> free = state_;        // x_k with U = 0
  const double deg = M_PI / 180.0;
  const Eigen::Vector3d p0 = state_.head<3>();
  const double yaw = std::atan2(goal_(1) - p0(1), goal_(0) - p0(0));
  for (int k = 1; k <= kMpcStages; ++k) {
    S = (a_ * S).eval();
    S.block(0, (k - 1) * kMpcInputs, kMpcStates, kMpcInputs) += b_;
    free = a_ * free;
    // Cost: position towards the goal (heavier at the end), velocity damping.
    Eigen::Matrix<double, kMpcStates, 1> q = Eigen::Matrix<double, kMpcStates, 1>::Zero();
    q.head<3>().setConstant(k == kMpcStages ? 10.0 : 1.0);
    q.segment<3>(3).setConstant(0.1);
    Eigen::Matrix<double, kMpcStates, 1> ref = Eigen::Matrix<double, kMpcStates, 1>::Zero();
    ref.head<3>() = goal_;
    H.topLeftCorner(nu, nu) += S.transpose() * q.asDiagonal() * S;
    g.head(nu) += S.transpose() * q.asDiagonal() * (free - ref);
    // Rows of this stage.
    const int r0 = (k - 1) * kMpcRowsPerStage;
    const double limits[5] = {3.0, 3.0, 1.0, 12 * deg, 12 * deg};
    const int states[5] = {3, 4, 5, 6, 7};
    for (int i = 0; i < 5; ++i) {
      set_row(d, r0 + i, S.row(states[i]));
      d.l(r0 + i) = -limits[i] - free(states[i]);
      d.u(r0 + i) = limits[i] - free(states[i]);
    }
    // Obstacles: half-planes n·p_k + s_o >= n·c_o + radius, linearised about the straight
    // path to the goal at 2 m/s.
    const double t = 0.06 * k;
    Eigen::Vector3d path = p0 + std::fmin(2.0 * t, (goal_ - p0).norm()) * (goal_ - p0).normalized();
    for (int o = 0; o < kMpcObstacles; ++o) {
      const int r = r0 + 5 + o;
      const Eigen::Vector3d c = obstacle_p_[o] + t * obstacle_v_[o];
      Eigen::Vector3d nrm = path - c;
      if (nrm.norm() < 1e-6) nrm << 0, 1, 0;
      nrm.normalize();
      set_row(d, r, nrm.transpose() * S.topRows(3));
      d.C(r, nu + o) = 1.0;
      d.l(r) = nrm.dot(c - free.head<3>()) + 0.9;
      d.u(r) = INFINITY;
    }
    // FOV pyramid from the current position, camera looking towards the goal.
    const double ch = std::cos(yaw), sh = std::sin(yaw);
    const double th = std::tan(43.5 * deg), tv = std::tan(29.0 * deg);
    Eigen::Matrix3d body;  // rows: body x, y, z axes in world
    body << ch, sh, 0, -sh, ch, 0, 0, 0, 1;
    Eigen::Matrix<double, 5, 3> planes;  // a·(p - p0)_body >= b
    planes << th, -1, 0, th, 1, 0, tv, 0, -1, tv, 0, 1, -1, 0, 0;
    const double offsets[5] = {-0.3, -0.3, -0.3, -0.3, -5.0};
    for (int f = 0; f < 5; ++f) {
      const int r = r0 + 5 + kMpcObstacles + f;
      const Eigen::RowVector3d a = planes.row(f) * body;
      set_row(d, r, a * S.topRows(3));
      d.C(r, nu + kMpcObstacles) = 1.0;
      d.l(r) = offsets[f] - a.dot(free.head<3>() - p0);
      d.u(r) = INFINITY;
    }
  }
  for (int j = 0; j < nu; ++j) H(j, j) += 0.5;  // input weight keeps H positive definite
  for (int s = 0; s < kMpcSlacks; ++s) {
    H(nu + s, nu + s) = 1.0;
    g(nu + s) = 100.0;
  }
  d.H.topLeftCorner(kMpcN, kMpcN) = 0.5 * (H + H.transpose());
  d.g.head(kMpcN) = g;
  const double ub[4] = {12 * deg, 12 * deg, 1.0, 90 * deg};
  for (int j = 0; j < nu; ++j) {
    d.lb(j) = -ub[j % 4];
    d.ub(j) = ub[j % 4];
  }
  for (int s = 0; s < kMpcSlacks; ++s) {
    d.lb(nu + s) = 0.0;
    d.ub(nu + s) = INFINITY;
  }
}

}  // namespace dodge::qp::bench
