// Condensing (issue 6, step 3): the QP's gradient is the NLP objective's gradient (Gauss-Newton
// keeps it exact), its rows are the constraints' linearisations, H is symmetric positive definite.
#include <catch2/catch.hpp>
#include <memory>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/speed_polygon.hpp"
#include "dodge/plan/stage_cost.hpp"
#include "plan_test_support.hpp"
#include "support/symmetric_eigenvalues.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
struct Fixture {
  MpcParams params;
  std::unique_ptr<CcMpc> mpc;
  PredictedObstacleList obstacles;
  Goal goal;
  MpcPlan plan;  // the plan the linearisation point is shifted from
  Fixture() {
    params.num_stages = 12;
    mpc = std::make_unique<CcMpc>(params);
    goal.p_w = Vec3(6.0, 0.5, 1.5);
    obstacles.push_back(test::constant_velocity_obstacle(
        3, Vec3(2.5, 0.2, 1.5), Vec3(0.0, -0.8, 0.0), Vec3(0.3, 0.3, 0.9), 0.3, 12, 0.06));
    obstacles.push_back(test::constant_velocity_obstacle(
        5, Vec3(3.0, -1.0, 1.2), Vec3(-0.5, 0.0, 0.0), Vec3(0.4, 0.2, 0.8), -0.6, 12, 0.06));
    MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
    s.x[kVx] = 1.0;
    InputVector u;
    for (int i = 0; i < 4; ++i) {
      REQUIRE(mpc->step(s, goal, obstacles, &u) == Status::Ok);
      s.x = mpc->plan().x[1];
      s.t_s += params.dt_s;
    }
    plan = mpc->plan();
    // Prepare about the shifted plan and feed back exactly its predicted state: dx0 = 0.
    REQUIRE(mpc->prepare(s, goal, obstacles) == Status::Ok);
    REQUIRE(mpc->feedback(s, &u) == Status::Ok);
  }
  // The linearisation point: the plan shifted by one stage.
  void nominal(InputVector* u, StateVector* x0) const {
    const int n = params.num_stages;
    for (int k = 0; k < n; ++k) u[k] = plan.u[k + 1 < n ? k + 1 : n - 1];
    *x0 = plan.x[1];
  }
  double objective(const InputVector* u, const StateVector& x0) const {
    StateVector x[kMaxHorizon + 1];
    x[0] = x0;
    roll_out(params, params.num_stages, u, x);
    const double slack[kMaxMpcObstacles + 1] = {};
    return mpc_objective(mpc->problem(), params, x, u, slack, 3);
  }
};
}  // namespace

TEST_CASE("condensed gradient equals the finite-difference gradient of the NLP objective",
          "[plan]") {
  Fixture f;
  const CondensedQp& cqp = f.mpc->condensed_qp();
  InputVector u[kMaxHorizon];
  StateVector x0;
  f.nominal(u, &x0);
  const int n = f.params.num_stages;
  const double h = 1e-6;
  for (int j = 0; j < kInputDim * n; ++j) {
    InputVector up[kMaxHorizon], um[kMaxHorizon];
    for (int k = 0; k < n; ++k) up[k] = um[k] = u[k];
    up[j / 4][j % 4] += h;
    um[j / 4][j % 4] -= h;
    const double fd = (f.objective(up, x0) - f.objective(um, x0)) / (2 * h);
    INFO("variable " << j);
    REQUIRE(cqp.qp.g(j) == Approx(fd).epsilon(1e-5).margin(1e-6));
  }
  // Slacks: rho_1 at s = 0.
  REQUIRE(cqp.qp.g(cqp.layout.slack_var(VarKind::FovSlack)) == f.params.weights.slack_l1);
}

TEST_CASE("condensed rows are the linearisations of the chance and state constraints", "[plan]") {
  Fixture f;
  const CondensedQp& cqp = f.mpc->condensed_qp();
  const QpLayout& L = cqp.layout;
  const MpcProblem& pb = f.mpc->problem();
  InputVector u[kMaxHorizon];
  StateVector x0;
  f.nominal(u, &x0);
  const int n = f.params.num_stages;
  auto chance = [&](const InputVector* uu, int k, int o) {
    StateVector x[kMaxHorizon + 1];
    x[0] = x0;
    roll_out(f.params, n, uu, x);
    const MpcObstacleStages& ob = pb.obstacles[o];
    return evaluate_chance_constraint(x[k].segment<3>(kPx), ob.p_w[k], ob.sqrt_shape[k],
                                      pb.sigma_mav[k] + ob.sigma_p_w[k], pb.chance_c).g;
  };
  const double h = 1e-6;
  for (int k = 1; k <= n; k += 3)
    for (int o = 0; o < 2; ++o) {
      const int r = L.row(RowKind::Chance, k, o);
      REQUIRE(-cqp.qp.l(r) == Approx(chance(u, k, o)).margin(1e-12));
      REQUIRE(cqp.qp.C(r, L.slack_var(VarKind::ChanceSlack, o)) == 1.0);
      for (int j = 0; j < kInputDim * n; j += 3) {
        InputVector up[kMaxHorizon], um[kMaxHorizon];
        for (int i = 0; i < n; ++i) up[i] = um[i] = u[i];
        up[j / 4][j % 4] += h;
        um[j / 4][j % 4] -= h;
        const double fd = (chance(up, k, o) - chance(um, k, o)) / (2 * h);
        REQUIRE(cqp.qp.C(r, j) == Approx(fd).margin(1e-6));
      }
    }
  // Velocity rows are the rows of dx_k/dU; bounds are the limits minus the nominal.
  StateVector x[kMaxHorizon + 1];
  x[0] = x0;
  roll_out(f.params, n, u, x);
  const int r = L.row(RowKind::State, n, 0);  // the vx facet at stage N
  REQUIRE(cqp.qp.u(r) ==
          Approx(speed_polygon_bound(f.params.limits.max_vxy_mps) - x[n][kVx]).margin(1e-12));
}

TEST_CASE("condensed Hessian is symmetric positive definite", "[plan]") {
  Fixture f;
  const CondensedQp& cqp = f.mpc->condensed_qp();
  const int nv = cqp.layout.num_vars;
  Eigen::MatrixXd h = cqp.qp.H.topLeftCorner(nv, nv);
  REQUIRE((h - h.transpose()).cwiseAbs().maxCoeff() == 0.0);
  REQUIRE(test::min_symmetric_eigenvalue(h) > 0.0);
}

TEST_CASE("static slacks: one per block of consecutive stages, each a variable of its own", "[unit]") {
  const MpcParams p;
  SECTION("25 stages: five blocks of five") {
    const QpLayout l = make_layout(p, 25, 2, 4);
    REQUIRE(l.num_static_slacks == kMaxStaticSlacks);
    CHECK(l.num_vars == l.slack_static + kMaxStaticSlacks);
    for (int k = 1; k <= 25; ++k) CHECK(l.static_block(k) == (k - 1) / 5);
    for (int g = 0; g < kMaxStaticSlacks; ++g) {
      CHECK(l.slack_var(VarKind::StaticSlack, g) == l.slack_static + g);
      CHECK(slack_penalty(l, p, l.slack_slot(VarKind::StaticSlack, g)).l1 == p.static_obstacles.slack_l1);
    }
    CHECK(slack_penalty(l, p, l.slack_slot(VarKind::FovSlack)).l1 == p.weights.slack_l1);
    CHECK(slack_penalty(l, p, l.slack_slot(VarKind::ChanceSlack, 1)).l1 == p.weights.slack_l1);
  }
  SECTION("fewer stages than blocks: a slack per stage") {
    const QpLayout l = make_layout(p, 3, 1, 2);
    REQUIRE(l.num_static_slacks == 3);
    for (int k = 1; k <= 3; ++k) CHECK(l.static_block(k) == k - 1);
  }
  SECTION("no static rows: no static slack") {
    const QpLayout l = make_layout(p, 25, 2, 0);
    CHECK(l.num_static_slacks == 0);
    CHECK(l.num_vars == l.slack_static);
  }
}
