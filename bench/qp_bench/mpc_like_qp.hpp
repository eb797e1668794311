#pragma once
// MPC-shaped QPs for the QP solver's tests and benchmarks (host code, not core): the condensed
// QP of a linearised Bebop 2 model (docs/design.md "Bebop model", about hover) over N = 25 stages of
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

#include "dodge/plan/mpc_qp_solver.hpp"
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
  using MpcQpDataType = QpData<plan::kMaxQpVars, plan::kMaxQpRows>;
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
  // (compiled once, in mpc_like_qp.cpp, at the MPC's QP capacities: every user has that size)
  void build(MpcQpDataType& d) const;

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
