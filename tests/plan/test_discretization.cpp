// The MPC's discrete model: RK4 over dt with exact sensitivities (issue 6, step 1).
#include <catch2/catch.hpp>
#include <random>

#include "dodge/plan/discretization.hpp"
#include "dodge/plan/linearization.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
StateVector random_state(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StateVector x;
  for (int i = 0; i < 3; ++i) x[kPx + i] = 3.0 * u(rng);
  for (int i = 0; i < 3; ++i) x[kVx + i] = 2.0 * u(rng);
  x[kPhi] = 0.3 * u(rng);
  x[kTheta] = 0.3 * u(rng);
  x[kPsi] = 3.0 * u(rng);
  return x;
}
InputVector random_input(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return InputVector(0.2 * u(rng), 0.2 * u(rng), u(rng), 1.5 * u(rng));
}
}  // namespace

TEST_CASE("continuous Jacobian of the Bebop model matches central differences", "[plan]") {
  std::mt19937_64 rng(1);
  const BebopModelParams m;
  for (int trial = 0; trial < 50; ++trial) {
    const StateVector x = random_state(rng);
    const InputVector u = random_input(rng);
    StateJacobian jx;
    InputJacobian ju;
    bebop_jacobian(x, m, &jx, &ju);
    const double h = 1e-6;
    for (int j = 0; j < kStateDim; ++j) {
      StateVector xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      const StateVector fd = (bebop_dynamics<double>(xp, u, m) - bebop_dynamics<double>(xm, u, m)) / (2 * h);
      REQUIRE((fd - jx.col(j)).cwiseAbs().maxCoeff() < 1e-7);
    }
    for (int j = 0; j < kInputDim; ++j) {
      InputVector up = u, um = u;
      up[j] += h;
      um[j] -= h;
      const StateVector fd = (bebop_dynamics<double>(x, up, m) - bebop_dynamics<double>(x, um, m)) / (2 * h);
      REQUIRE((fd - ju.col(j)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("RK4 sensitivities A and B are the exact derivatives of the RK4 map", "[plan]") {
  std::mt19937_64 rng(2);
  const BebopModelParams m;
  for (int substeps : {1, 2, 3}) {
    for (int trial = 0; trial < 30; ++trial) {
      const StateVector x = random_state(rng);
      const InputVector u = random_input(rng);
      StateJacobian a;
      InputJacobian b;
      const StateVector xn = rk4_step_with_sensitivities(x, u, 0.06, substeps, m, &a, &b);
      REQUIRE((xn - rk4_step(x, u, 0.06, substeps, m)).cwiseAbs().maxCoeff() == 0.0);
      const double h = 1e-6;
      for (int j = 0; j < kStateDim; ++j) {
        StateVector xp = x, xm = x;
        xp[j] += h;
        xm[j] -= h;
        const StateVector fd = (rk4_step(xp, u, 0.06, substeps, m) - rk4_step(xm, u, 0.06, substeps, m)) / (2 * h);
        INFO("substeps " << substeps << " column " << j);
        REQUIRE((fd - a.col(j)).cwiseAbs().maxCoeff() < 1e-8);
      }
      for (int j = 0; j < kInputDim; ++j) {
        InputVector up = u, um = u;
        up[j] += h;
        um[j] -= h;
        const StateVector fd = (rk4_step(x, up, 0.06, substeps, m) - rk4_step(x, um, 0.06, substeps, m)) / (2 * h);
        REQUIRE((fd - b.col(j)).cwiseAbs().maxCoeff() < 1e-8);
      }
    }
  }
}

TEST_CASE("RK4 over 60 ms agrees with a 1 kHz integration of the model", "[plan]") {
  std::mt19937_64 rng(3);
  const BebopModelParams m;
  double worst = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const StateVector x = random_state(rng);
    const InputVector u = random_input(rng);
    const StateVector coarse = rk4_step(x, u, 0.06, 2, m);
    const StateVector fine = rk4_step(x, u, 0.06, 60, m);
    worst = std::max(worst, (coarse - fine).cwiseAbs().maxCoeff());
  }
  INFO("worst deviation " << worst);
  REQUIRE(worst < 1e-6);
}

TEST_CASE("condensed sensitivities dx_k/dU and dx_k/dx0 match finite differences of the roll-out",
          "[plan]") {
  std::mt19937_64 rng(4);
  MpcParams params;
  params.num_stages = 10;
  Linearization lin;
  lin.num_stages = 10;
  lin.x[0] = random_state(rng);
  for (int k = 0; k < 10; ++k) lin.u[k] = random_input(rng);
  linearize(params, &lin);
  const double h = 1e-6;
  for (int j = 0; j < 10 * kInputDim; ++j) {
    InputVector up[kMaxHorizon], um[kMaxHorizon];
    for (int k = 0; k < 10; ++k) up[k] = um[k] = lin.u[k];
    up[j / 4][j % 4] += h;
    um[j / 4][j % 4] -= h;
    StateVector xp[kMaxHorizon + 1], xm[kMaxHorizon + 1];
    xp[0] = xm[0] = lin.x[0];
    roll_out(params, 10, up, xp);
    roll_out(params, 10, um, xm);
    for (int k = 1; k <= 10; ++k) {
      const StateVector fd = (xp[k] - xm[k]) / (2 * h);
      REQUIRE((fd - lin.dx_du[k].col(j)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
  for (int j = 0; j < kStateDim; ++j) {
    StateVector xp[kMaxHorizon + 1], xm[kMaxHorizon + 1];
    xp[0] = xm[0] = lin.x[0];
    xp[0][j] += h;
    xm[0][j] -= h;
    roll_out(params, 10, lin.u, xp);
    roll_out(params, 10, lin.u, xm);
    const StateVector fd = (xp[10] - xm[10]) / (2 * h);
    REQUIRE((fd - lin.dx_dx0[10].col(j)).cwiseAbs().maxCoeff() < 1e-7);
  }
}
