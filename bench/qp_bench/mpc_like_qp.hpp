#pragma once
// MPC-shaped QPs for the QP solver's tests and benchmarks (host code, not core): the condensed
// QP of a linearised Bebop 2 model (DESIGN.md "MAV model", about hover) over N = 25 stages of
// 60 ms, with decision variables U = [u_0 .. u_24] (4 each) and 7 slacks (6 obstacles, 1 FOV):
//   n = 107, rows per stage: |vx|,|vy| <= 3, |vz| <= 1, |phi|,|theta| <= 12 deg (two-sided),
//   6 obstacle half-planes and 5 FOV planes (one-sided, softened by a slack) -> m = 400.
// Input bounds are bounds; slacks are >= 0 with an L1 + small quadratic penalty (erratum 7).
// MpcLikeScenario::advance() moves the state by the plan's first input and the obstacles by
// their velocities, so consecutive QPs change slowly, as in a real-time-iteration MPC.
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "dodge/qp/qp_solver.hpp"
#include "dodge/qp/qp_types.hpp"

namespace dodge::qp::bench {

constexpr int kMpcStages = 25;
constexpr int kMpcInputs = 4;
constexpr int kMpcStates = 9;
constexpr int kMpcObstacles = 6;
constexpr int kMpcSlacks = kMpcObstacles + 1;
constexpr int kMpcN = kMpcStages * kMpcInputs + kMpcSlacks;  // 107
constexpr int kMpcRowsPerStage = 5 + kMpcObstacles + 5;
constexpr int kMpcM = kMpcStages * kMpcRowsPerStage;          // 400

class MpcLikeScenario {
 public:
  explicit MpcLikeScenario(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    state_.setZero();
    state_(2) = 1.5;
    state_(3) = 1.0 + 0.5 * uni(rng);  // already moving forward
    goal_ << 5.0, 2.0 * uni(rng), 1.5 + 0.5 * uni(rng);
    for (int o = 0; o < kMpcObstacles; ++o) {
      obstacle_p_[o] << 2.0 + 1.5 * o + 0.5 * uni(rng), 1.2 * uni(rng), 1.5 + 0.3 * uni(rng);
      obstacle_v_[o] << 0.3 * uni(rng), 0.8 * uni(rng), 0.0;
    }
    discretise();
  }

  // Fills d with the condensed QP at the current state (n = 107, m = 400).
  template <int NMax, int MMax>
  void build(QpData<NMax, MMax>& d) const {
    static_assert(NMax >= kMpcN && MMax >= kMpcM, "MPC-like QP needs n >= 107, m >= 400");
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

  // Applies the plan's first input for one 60 ms step and moves the obstacles.
  void advance(const Eigen::Vector4d& u0) {
    state_ = a_ * state_ + b_ * u0;
    for (int o = 0; o < kMpcObstacles; ++o) obstacle_p_[o] += 0.06 * obstacle_v_[o];
  }

 private:
  template <int NMax, int MMax, typename Row>
  static void set_row(QpData<NMax, MMax>& d, int r, const Row& row) {
    for (int j = 0; j < row.cols(); ++j) d.C(r, j) = row(j);
  }

  // Euler with 10 ms substeps of the hover linearisation of the Bebop model.
  void discretise() {
    Eigen::Matrix<double, kMpcStates, kMpcStates> a = Eigen::Matrix<double, kMpcStates, kMpcStates>::Zero();
    Eigen::Matrix<double, kMpcStates, kMpcInputs> b = Eigen::Matrix<double, kMpcStates, kMpcInputs>::Zero();
    a(0, 3) = a(1, 4) = a(2, 5) = 1.0;
    a(3, 3) = -0.25;
    a(3, 7) = 9.81;
    a(4, 4) = -0.33;
    a(4, 6) = -9.81;
    a(5, 5) = -1.0 / 0.3367;
    b(5, 2) = 1.2270 / 0.3367;
    a(6, 6) = -1.0 / 0.2368;
    b(6, 0) = 1.1260 / 0.2368;
    a(7, 7) = -1.0 / 0.2318;
    b(7, 1) = 1.1075 / 0.2318;
    b(8, 3) = 1.0;
    const double h = 0.01;
    const Eigen::Matrix<double, kMpcStates, kMpcStates> m =
        Eigen::Matrix<double, kMpcStates, kMpcStates>::Identity() + h * a;
    a_.setIdentity();
    b_.setZero();
    for (int i = 0; i < 6; ++i) {
      b_ = m * b_ + h * b;
      a_ = m * a_;
    }
  }

  Eigen::Matrix<double, kMpcStates, 1> state_;
  Eigen::Vector3d goal_;
  Eigen::Vector3d obstacle_p_[kMpcObstacles], obstacle_v_[kMpcObstacles];
  Eigen::Matrix<double, kMpcStates, kMpcStates> a_;
  Eigen::Matrix<double, kMpcStates, kMpcInputs> b_;
};

// The previous step's active set shifted by one stage (stage k+1 -> k; the last stage and the
// slacks keep their state), as the MPC passes it.
template <int NMax, int MMax>
QpActiveSet<NMax, MMax> shift_mpc_active_set(const QpActiveSet<NMax, MMax>& a) {
  QpActiveSet<NMax, MMax> s;
  constexpr int nu = kMpcStages * kMpcInputs;
  for (int j = 0; j < nu; ++j) s.bounds[j] = a.bounds[j + kMpcInputs < nu ? j + kMpcInputs : j];
  for (int j = nu; j < kMpcN; ++j) s.bounds[j] = a.bounds[j];
  for (int r = 0; r < kMpcM; ++r)
    s.rows[r] = a.rows[r + kMpcRowsPerStage < kMpcM ? r + kMpcRowsPerStage : r];
  return s;
}

// A closed-loop sequence of MPC-like QPs (BM_QpSolve's): `steps` QPs of scenario `seed`, each
// with the shifted active set of the previous step's (cold) solution as its warm start.
template <int NMax, int MMax>
struct MpcLikeSequence {
  std::vector<std::unique_ptr<QpData<NMax, MMax>>> qps;
  std::vector<QpActiveSet<NMax, MMax>> warm;
};

template <int NMax, int MMax>
MpcLikeSequence<NMax, MMax> make_mpc_like_sequence(unsigned seed, int steps) {
  MpcLikeSequence<NMax, MMax> seq;
  MpcLikeScenario scenario(seed);
  auto solver = std::make_unique<QpSolver<NMax, MMax>>();
  QpActiveSet<NMax, MMax> previous;
  for (int step = 0; step <= steps; ++step) {
    auto d = std::make_unique<QpData<NMax, MMax>>();
    scenario.build(*d);
    solver->solve(*d);
    if (step > 0) {  // the first step has nothing to warm-start from
      seq.warm.push_back(shift_mpc_active_set(previous));
      seq.qps.push_back(std::move(d));
    }
    previous = solver->solution().active;
    scenario.advance(solver->solution().x.template head<4>());
  }
  return seq;
}

}  // namespace dodge::qp::bench
