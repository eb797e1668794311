// CcMpc as a product: bad inputs, fallbacks, bounds, no allocation, bit-identical repeats.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/discretization.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/fallback.hpp"
#include "dodge/math/erfinv.hpp"
#include "dodge/plan/fov.hpp"
#include "dodge/plan/merit.hpp"
#include "dodge/plan/stage_cost.hpp"
#include "dodge/plan/static_constraint.hpp"
#include "dodge/plan/speed_polygon.hpp"
#include "plan_test_support.hpp"
#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
using test::command_within_bounds;
Goal goal_ahead() {
  Goal g;
  g.p_w = Vec3(8.0, 0.0, 1.5);
  return g;
}
PredictedObstacleList crossing_walker(const MpcParams& p, double t) {
  PredictedObstacleList obs;
  obs.push_back(test::constant_velocity_obstacle(1, Vec3(4.0, -4.0 + 1.2 * t, 0.85),
                                                 Vec3(0.0, 1.2, 0.0), Vec3(0.35, 0.35, 1.47),
                                                 0.0, p.num_stages, p.dt_s));
  return obs;
}
// Runs `steps` steps with the model (RK4, 1 ms) as plant; calls check(step, mpc, u) after each.
template <typename Check>
void fly(CcMpc& mpc, int steps, Check&& check) {
  const MpcParams& p = mpc.params();
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  for (int i = 0; i < steps; ++i) {
    s.t_s = i * p.dt_s;
    InputVector u;
    const InputVector lin_u0 = test::next_linearization_u0(mpc);
    mpc.step(s, goal_ahead(), crossing_walker(p, s.t_s), &u);
    check(i, mpc, u, lin_u0);
    s.x = rk4_step(s.x, u, p.dt_s, 60, p.model);
  }
}
}  // namespace

TEST_CASE("a nominal step reports its QP, slacks and margins", "[plan]") {
  auto mpc = std::make_unique<CcMpc>();
  REQUIRE(mpc->init_status() == Status::Ok);
  fly(*mpc, 40, [](int, const CcMpc& m, const InputVector& u, const InputVector& lin_u0) {
    const MpcInfo& info = m.info();
    REQUIRE(info.status == Status::Ok);
    REQUIRE_FALSE(info.fallback);
    REQUIRE(info.qp_status == qp::QpStatus::Solved);
    REQUIRE(info.sqp_iterations == 1);
    REQUIRE(info.qp_variables == 4 * 25 + 1 + 1);
    REQUIRE(info.qp_rows == 25 * (1 + 6 + 5));  // chance, 4 speed facets vz pz, FOV
    REQUIRE(info.max_braking_slack == 0.0);  // no braking rows by default
    // The walker crosses well ahead: no step needs a slack, and the plan stays strictly
    // inside its chance and FOV constraints (margins of the nonlinear rows on the plan).
    REQUIRE(info.max_obstacle_slack == 0.0);
    REQUIRE(info.fov_slack == 0.0);
    REQUIRE(info.min_chance_margin > 0.0);
    REQUIRE(info.min_fov_margin > 0.0);
    REQUIRE(std::isfinite(info.objective));
    REQUIRE(test::unclamped_input_excess(m, lin_u0) <= test::kInputBoundTolerance);
    REQUIRE(u == m.plan().u[0]);
  });
}

TEST_CASE("bad inputs give InvalidInput or a flagged fallback and a safe bounded command",
          "[plan]") {
  auto mpc = std::make_unique<CcMpc>();
  const MpcParams& p = mpc->params();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  s.x[kVx] = 1.0;
  InputVector u;
  SECTION("before any plan: NaN state brakes") {
    MavState bad = s;
    bad.x[kVy] = nan;
    REQUIRE(mpc->step(bad, goal_ahead(), {}, &u) == Status::InvalidInput);
    REQUIRE(mpc->info().fallback);
    REQUIRE(mpc->info().fallback_kind == FallbackKind::Brake);
    REQUIRE(command_within_bounds(u, p.limits));
  }
  SECTION("with a plan") {
    REQUIRE(mpc->step(s, goal_ahead(), crossing_walker(p, 0.0), &u) == Status::Ok);
    const MpcPlan plan = mpc->plan();
    SECTION("NaN state: the shifted plan is followed") {
      MavState bad = s;
      bad.x[kPx] = nan;
      REQUIRE(mpc->step(bad, goal_ahead(), {}, &u) == Status::InvalidInput);
      REQUIRE(mpc->info().fallback_kind == FallbackKind::ShiftedPlan);
      REQUIRE(u == clamp_command(plan.u[1], p.limits));
    }
    SECTION("NaN goal") {
      Goal g = goal_ahead();
      g.p_w.y() = nan;
      REQUIRE(mpc->step(s, g, {}, &u) == Status::InvalidInput);
      REQUIRE(mpc->info().fallback);
      REQUIRE(command_within_bounds(u, p.limits));
    }
    SECTION("non-PD state covariance") {
      MavState bad = s;
      bad.gamma(0, 0) = -1.0;
      REQUIRE(mpc->step(bad, goal_ahead(), {}, &u) == Status::InvalidInput);
      REQUIRE(mpc->info().fallback);
    }
    SECTION("non-PD obstacle covariance, wrong dt, NaN position") {
      PredictedObstacleList obs = crossing_walker(p, 0.0);
      obs[0].sigma_p_w[7] = -Mat3::Identity();
      REQUIRE(mpc->step(s, goal_ahead(), obs, &u) == Status::InvalidInput);
      obs = crossing_walker(p, 0.0);
      obs[0].dt_s = 0.05;
      REQUIRE(mpc->step(s, goal_ahead(), obs, &u) == Status::InvalidInput);
      obs = crossing_walker(p, 0.0);
      obs[0].p_w[3].z() = nan;
      REQUIRE(mpc->step(s, goal_ahead(), obs, &u) == Status::InvalidInput);
      REQUIRE(mpc->info().fallback_kind == FallbackKind::ShiftedPlan);
      REQUIRE(command_within_bounds(u, p.limits));
    }
    SECTION("an obstacle inside the MAV: flagged, escapes with slack, bounded") {
      PredictedObstacleList obs;
      obs.push_back(test::constant_velocity_obstacle(9, s.x.head<3>() + Vec3(0.05, 0.02, 0.0),
                                                     Vec3::Zero(), Vec3(0.3, 0.3, 0.5), 0.0,
                                                     p.num_stages, p.dt_s));
      const Status st = mpc->step(s, goal_ahead(), obs, &u);
      REQUIRE((st == Status::Ok || mpc->info().fallback));
      REQUIRE(mpc->info().inside_obstacle);
      if (st == Status::Ok) REQUIRE(mpc->info().max_obstacle_slack > 0.0);
      REQUIRE(command_within_bounds(u, p.limits));
    }
  }
}

TEST_CASE("invalid parameters are rejected and the MPC only brakes", "[plan]") {
  MpcParams p;
  p.num_stages = 40;
  auto mpc = std::make_unique<CcMpc>(p);
  REQUIRE(mpc->init_status() == Status::InvalidInput);
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  s.x[kVx] = 2.0;
  InputVector u;
  REQUIRE(mpc->step(s, goal_ahead(), {}, &u) == Status::InvalidInput);
  REQUIRE(mpc->info().fallback_kind == FallbackKind::Brake);
  REQUIRE(u[kThetaCmd] < 0.0);  // nose up against the forward motion
  REQUIRE(command_within_bounds(u, mpc->params().limits));
  MpcParams q;
  q.weights.input_vz = 0.0;  // would make H singular
  REQUIRE(validate(q) == Status::InvalidInput);
  q = MpcParams{};
  q.collision_probability = 0.7;
  REQUIRE(validate(q) == Status::InvalidInput);
}

TEST_CASE("a failing QP: the shifted plan while it lasts, then braking to hover", "[plan]") {
  MpcParams p;
  auto mpc = std::make_unique<CcMpc>(p);
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  InputVector u;
  for (int i = 0; i < 10; ++i) {
    REQUIRE(mpc->step(s, goal_ahead(), {}, &u) == Status::Ok);
    s.x = rk4_step(s.x, u, p.dt_s, 60, p.model);
  }
  const MpcPlan plan = mpc->plan();
  // A state outside every bound makes the QP's data invalid: NaN is caught earlier, so use a
  // QP that cannot finish: one iteration allowed.
  p.qp_max_iterations = 1;
  auto starved = std::make_unique<CcMpc>(p);
  MavState s2 = test::hover_state(Vec3(0.0, 0.0, 1.5));
  s2.x[kVx] = 2.5;
  int shifted = 0, braked = 0;
  for (int i = 0; i < 40; ++i) {
    starved->step(s2, goal_ahead(), crossing_walker(p, 0.0), &u);
    const MpcInfo& info = starved->info();
    REQUIRE(command_within_bounds(u, p.limits));
    if (info.fallback) {
      REQUIRE(info.status != Status::Ok);
      if (info.fallback_kind == FallbackKind::ShiftedPlan) ++shifted;
      if (info.fallback_kind == FallbackKind::Brake) ++braked;
    }
    s2.x = rk4_step(s2.x, u, p.dt_s, 60, p.model);
  }
  INFO("shifted " << shifted << " braked " << braked);
  REQUIRE(braked > 0);
  // Braking slows the MAV down.
  REQUIRE(std::hypot(s2.x[kVx], s2.x[kVy]) < 2.5);
  (void)plan;
}

TEST_CASE("the MPC allocates nothing while it runs", "[plan]") {
  MpcParams params;
  int steps = 300;
  SECTION("RTI: one QP per step") {}
  SECTION("iterated SQP with its line search") {
    params.max_sqp_iterations = 20;
    steps = 60;
  }
  auto mpc = std::make_unique<CcMpc>(params);
  const MpcParams& p = mpc->params();
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  // Obstacle lists are built before the counted block.
  std::vector<PredictedObstacleList> obstacles;
  for (int i = 0; i < steps; ++i) obstacles.push_back(crossing_walker(p, i * p.dt_s));
  const Goal g = goal_ahead();
  int failures = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < steps; ++i) {
      s.t_s = i * p.dt_s;
      InputVector u;
      if (mpc->step(s, g, obstacles[i], &u) != Status::Ok) ++failures;
      s.x = rk4_step(s.x, u, p.dt_s, 6, p.model);
    }
  });
  REQUIRE(failures == 0);
}

TEST_CASE("identical inputs give bit-identical commands and plans", "[plan]") {
  REQUIRE_DETERMINISTIC([](test::ByteRecorder& rec) {
    auto mpc = std::make_unique<CcMpc>();
    fly(*mpc, 60, [&](int, const CcMpc& m, const InputVector& u, const InputVector&) {
      rec.add(u);
      rec.add(m.info().objective);
      rec.add(m.info().qp_iterations);
      for (int k = 0; k <= m.plan().num_stages; ++k) rec.add(m.plan().x[k]);
    });
  });
}

TEST_CASE("extra SQP iterations converge: the step shrinks to the tolerance", "[plan]") {
  MpcParams p;
  p.max_sqp_iterations = 100;  // Gauss-Newton converges linearly: 61 here (ellipsoidal potential)
  p.sqp_step_tolerance = 1e-9;
  // The braking rows hold their gate at the linearisation (braking_constraint.hpp): not a
  // smooth NLP constraint, so the iterated SQP need not settle with them; RTI (the default,
  // one iteration) is what they are for.
  p.braking.enabled = false;
  auto mpc = std::make_unique<CcMpc>(p);
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  s.x[kVx] = 1.0;
  InputVector u;
  REQUIRE(mpc->step(s, goal_ahead(), crossing_walker(p, 1.5), &u) == Status::Ok);
  INFO("iterations " << mpc->info().sqp_iterations << " last step " << mpc->info().step_inf_norm);
  REQUIRE(mpc->info().sqp_iterations > 1);
  REQUIRE(mpc->info().step_inf_norm <= 1e-9);
}

TEST_CASE("the horizontal speed limit is a norm: a diagonal dash stays within max_vxy", "[plan]") {
  // Goal 30 m away on the diagonal: the plan wants to fly as fast as allowed. A per-axis box
  // |vx|, |vy| <= max_vxy would let it reach sqrt(2) max_vxy; the polygon keeps |v_xy| <= max_vxy
  // and still allows its inscribed radius (speed_polygon.hpp) in every direction.
  MpcParams p;
  p.limits.max_vxy_mps = 1.0;
  p.max_sqp_iterations = 40;  // converged: the linearised rows hold on the nonlinear plan
  p.sqp_step_tolerance = 1e-10;
  auto mpc = std::make_unique<CcMpc>(p);
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5), kPi / 4);
  s.x[kVx] = s.x[kVy] = 0.6;
  Goal g;
  g.p_w = Vec3(21.0, 21.0, 1.5);
  InputVector u;
  double fastest = 0.0;
  for (int step = 0; step < 30; ++step) {
    REQUIRE(mpc->step(s, g, PredictedObstacleList{}, &u) == Status::Ok);
    const MpcPlan& plan = mpc->plan();
    for (int k = 1; k <= plan.num_stages; ++k) {
      const double v = std::hypot(plan.x[k][kVx], plan.x[k][kVy]);
      INFO("step " << step << " stage " << k << " speed " << v);
      REQUIRE(v <= p.limits.max_vxy_mps + 1e-6);
      fastest = std::fmax(fastest, v);
    }
    s.x = rk4_step(s.x, u, p.dt_s, 60, p.model);
    s.t_s += p.dt_s;
  }
  CHECK(fastest >= speed_polygon_bound(p.limits.max_vxy_mps) - 1e-3);
}

namespace {
// The SQP's iterates on a scenario, up to `last`, from one MPC step observed iterate by iterate
// (set_iterate_observer); iterate 0 is the hover guess. Each iterate's merit is evaluated here
// from its inputs, rolled out again, not taken from the MPC.
struct Iterate {
  double objective = 0.0, state_violation = 0.0, merit_penalty = 0.0;
};
struct IterateLog {
  const test::AvoidanceScenario* scenario = nullptr;
  const CcMpc* mpc = nullptr;
  std::vector<Iterate> iterates;
  bool in_order = true;  // no Catch2 assertion in the callback: it would throw through core
};
Iterate evaluate_iterate(const IterateLog& log, const InputVector* inputs, double merit_penalty) {
  const MpcParams& p = log.mpc->params();
  StateVector x[kMaxHorizon + 1];
  InputVector us[kMaxHorizon];
  for (int j = 0; j < p.num_stages; ++j) us[j] = inputs ? inputs[j] : InputVector::Zero();
  x[0] = log.scenario->state.x;
  roll_out(p, p.num_stages, us, x);
  const MeritValue m =
      evaluate_merit(log.mpc->problem(), p, log.mpc->condensed_qp().layout, x, us, 0.0);
  return {m.objective, m.state_violation, merit_penalty};
}
std::vector<Iterate> iterates(const test::AvoidanceScenario& sc, MpcParams p, int last) {
  p.max_sqp_iterations = last;
  p.sqp_step_tolerance = 0.0;
  auto mpc = std::make_unique<CcMpc>(p);
  IterateLog log{&sc, mpc.get(), {}};
  log.iterates.push_back({});  // iterate 0, evaluated once the step has set up its problem
  mpc->set_iterate_observer(
      [](void* context, int iteration, const MpcPlan& iterate, const MpcInfo& info) {
        auto* log = static_cast<IterateLog*>(context);
        log->in_order = log->in_order && iteration == static_cast<int>(log->iterates.size());
        log->iterates.push_back(evaluate_iterate(*log, iterate.u, info.merit_penalty));
      },
      &log);
  InputVector u;
  REQUIRE(mpc->step(sc.state, sc.goal, sc.obstacles, &u) == Status::Ok);
  log.iterates[0] = evaluate_iterate(log, nullptr, 0.0);
  REQUIRE(log.in_order);
  REQUIRE(static_cast<int>(log.iterates.size()) == mpc->info().sqp_iterations + 1);
  return log.iterates;
}
// M of iterate `at` with the penalty iterate k's line search used.
double merit(const std::vector<Iterate>& it, int at, int k) {
  return it[at].objective + it[k].merit_penalty * it[at].state_violation;
}
}  // namespace

TEST_CASE("iterated SQP: every iterate lowers the exact-penalty merit (line search)", "[plan]") {
  // Scenario 14 of the Ipopt cross-check's seed: a walker crossing ahead, where full SQP steps
  // overshoot (the merit rises between iterates) before the SQP settles.
  MpcParams p;
  std::mt19937_64 rng(8);
  test::AvoidanceScenario sc;
  for (int i = 0; i <= 14; ++i) sc = test::random_avoidance_scenario(rng, p);
  const std::vector<Iterate> searched = iterates(sc, p, 30);
  const int last = static_cast<int>(searched.size()) - 1;
  REQUIRE(last >= 10);  // the SQP does not settle at once on this scenario
  for (int k = 1; k <= last; ++k) {
    INFO("iterate " << k << ": merit " << merit(searched, k, k) << " after "
                    << merit(searched, k - 1, k) << ", nu " << searched[k].merit_penalty);
    REQUIRE(searched[k].merit_penalty >= p.weights.slack_l1);
    REQUIRE(merit(searched, k, k) <= merit(searched, k - 1, k) + 1e-9 * merit(searched, k - 1, k));
  }
  REQUIRE(searched[last].objective < searched[0].objective);
  // The same with full steps rises somewhere: this scenario does exercise the line search.
  p.sqp_line_search = false;
  const std::vector<Iterate> full = iterates(sc, p, 30);
  bool rose = false;
  for (int k = 1; k < static_cast<int>(full.size()); ++k) {
    const double nu = p.weights.slack_l1;
    const double now = full[k].objective + nu * full[k].state_violation;
    const double before = full[k - 1].objective + nu * full[k - 1].state_violation;
    rose = rose || now > before + 1e-9 * before;
  }
  CHECK(rose);
}

TEST_CASE("the merit is the objective at the smallest feasible slacks plus nu times V", "[plan]") {
  MpcParams p;
  auto mpc = std::make_unique<CcMpc>(p);
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  s.x[kVx] = -1.0;  // backing away: out of the camera's view
  InputVector u;
  PredictedObstacleList ahead;  // standing behind
  ahead.push_back(test::constant_velocity_obstacle(3, Vec3(-1.2, 0.0, 1.5), Vec3::Zero(),
                                                   Vec3(0.3, 0.3, 0.8), 0.0, p.num_stages, p.dt_s));
  REQUIRE(mpc->step(s, goal_ahead(), ahead, &u) == Status::Ok);
  const MpcProblem& pb = mpc->problem();
  const QpLayout& layout = mpc->condensed_qp().layout;
  StateVector x[kMaxHorizon + 1];
  InputVector us[kMaxHorizon];
  // Through the obstacle, then hard to the side and up: chance, FOV and state rows are violated.
  for (int k = 0; k < p.num_stages; ++k)
    us[k] = k < 12 ? InputVector(0.0, 0.0, 0.0, 0.0) : InputVector(0.5, 0.0, 1.0, 0.0);
  x[0] = s.x;
  roll_out(p, p.num_stages, us, x);
  const double nu = 100.0;
  const MeritValue m = evaluate_merit(pb, p, layout, x, us, nu);
  double worst_chance = 0.0, worst_fov = 0.0, violation = 0.0;
  const double vb = speed_polygon_bound(p.limits.max_vxy_mps);
  for (int k = 1; k <= p.num_stages; ++k) {
    const Vec3 pk = x[k].segment<3>(kPx);
    const MpcObstacleStages& ob = pb.obstacles[0];
    worst_chance = std::fmax(worst_chance,
                             -evaluate_chance_constraint(pk, ob.p_w[k], ob.sqrt_shape[k],
                                                         pb.sigma_mav[k] + ob.sigma_p_w[k],
                                                         pb.chance_c).g);
    worst_fov = std::fmax(worst_fov, -fov_margin(pb.fov, pk));
    for (int j = 0; j < kSpeedPolygonRows; ++j) {
      const SpeedPolygonRow r = speed_polygon_row(j);
      violation += std::fmax(0.0, std::fabs(r.cos_theta * x[k][kVx] + r.sin_theta * x[k][kVy]) - vb);
    }
    violation += std::fmax(0.0, std::fabs(x[k][kVz]) - p.limits.max_vz_mps);
    violation += std::fmax(0.0, x[k][kPz] - p.workspace.max_w.z()) +
                 std::fmax(0.0, p.workspace.min_w.z() - x[k][kPz]);
  }
  REQUIRE(worst_chance > 0.0);
  REQUIRE(worst_fov > 0.0);
  REQUIRE(violation > 0.0);
  CHECK(m.slacks[0] == Approx(worst_chance).epsilon(1e-12));
  CHECK(m.slacks[1] == Approx(worst_fov).epsilon(1e-12));
  CHECK(m.state_violation == Approx(violation).epsilon(1e-9));
  CHECK(m.objective == Approx(mpc_objective(pb, p, x, us, m.slacks, 2)).epsilon(1e-14));
  CHECK(m.merit == Approx(m.objective + nu * violation).epsilon(1e-14));
}

namespace {
// A goal 8 m ahead and 2 m to the right, and a wall across the straight path to it (x 3 to
// 3.3 m, y -1 to 3 m, floor to above the ceiling): the way is around the wall's y = -1 end.
Goal goal_beyond_wall() {
  Goal g;
  g.p_w = Vec3(8.0, -2.0, 1.5);
  return g;
}
StaticBoxList wall_across_path() {
  StaticBox wall;
  wall.min_w = Vec3(3.0, -1.0, 0.0);
  wall.max_w = Vec3(3.3, 3.0, 3.5);
  wall.id = 42;
  StaticBoxList boxes;
  boxes.push_back(wall);
  return boxes;
}
// Flies `steps` steps from hover at (0, 0, 1.5) toward goal_beyond_wall() with statics and no
// moving obstacles; calls check(step, mpc, state) after each.
template <typename Check>
void fly_with_statics(CcMpc& mpc, const StaticBoxList& statics, int steps, Check&& check) {
  const MpcParams& p = mpc.params();
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  for (int i = 0; i < steps; ++i) {
    s.t_s = i * p.dt_s;
    InputVector u;
    mpc.step(s, goal_beyond_wall(), {}, statics, &u);
    check(i, mpc, s);
    s.x = rk4_step(s.x, u, p.dt_s, 6, p.model);
  }
}
}  // namespace

TEST_CASE("a wall between start and goal: every planned ball stays out of it", "[plan]") {
  auto mpc = std::make_unique<CcMpc>();
  const MpcParams& p = mpc->params();
  const StaticBoxList statics = wall_across_path();
  const double r = p.mav_radius_m;
  double closest_flown = INFINITY, worst_static_slack = 0.0;
  MavState last;
  fly_with_statics(*mpc, statics, 250, [&](int, const CcMpc& m, const MavState& s) {
    const MpcInfo& info = m.info();
    REQUIRE(info.status == Status::Ok);
    REQUIRE(info.num_static_boxes == 1);
    // FOV, and a static slack per block of stages.
    REQUIRE(info.qp_variables == 4 * 25 + 1 + (info.num_static_faces > 0 ? kMaxStaticSlacks : 0));
    worst_static_slack = std::fmax(worst_static_slack, info.static_slack);
    // One box: each stage's face is its separating plane, so the ball's distance to the wall is
    // at least r + margin plus the face margin on the plan (min_static_margin, which the
    // linearisation of the dynamics and the slack may make negative).
    for (int k = 1; k <= m.plan().num_stages; ++k) {
      const double d = box_closest_point(statics[0], m.plan().x[k].segment<3>(kPx)).distance_m;
      if (m.problem().static_faces[k].count > 0)
        REQUIRE(d >= r + p.static_obstacles.margin_m + std::fmin(0.0, info.min_static_margin) - 1e-9);
    }
    REQUIRE(info.min_static_margin >= -0.05);
    closest_flown = std::fmin(closest_flown, box_closest_point(statics[0], s.x.segment<3>(kPx)).distance_m);
    last = s;
  });
  // The flown MAV kept its ball out of the wall and got past it toward the goal.
  CHECK(closest_flown >= r);
  CHECK(last.x[kPx] > 3.3 + r);
  CHECK((last.x.segment<3>(kPx) - goal_beyond_wall().p_w).norm() < 1.0);
  CHECK(worst_static_slack < 0.05);
}

TEST_CASE("static faces' chance term: the estimate's Sigma_0 at every stage, eq. 18's, or none",
          "[plan]") {
  // Three MPCs, one step each from the same hover 2 m before the wall with the estimator's
  // sigma 0.04 m: the same shifted plan, so the same faces, whose offsets differ from the
  // uncertainty-free ones by exactly c sqrt(2 n^T Sigma n) with the mode's Sigma.
  MavState s = test::hover_state(Vec3(1.0, 0.0, 1.5));
  s.gamma = StateCovariance::Identity() * (0.04 * 0.04);
  const StaticBoxList statics = wall_across_path();
  // A fourth with the wall mapped at sigma_b 0.03 m and the faces' own delta 0.005: Sigma_0's
  // term with sigma_b^2 added, scaled by erfinv(1 - 2 x 0.005).
  StaticBoxList mapped = statics;
  for (StaticBox& b : mapped) b.sigma_m = 0.03;
  const double static_delta = 0.005;
  auto step = [&](StaticFaceUncertainty mode, const StaticBoxList& boxes, double delta) {
    MpcParams params;
    params.static_obstacles.position_uncertainty = mode;
    params.static_obstacles.collision_probability = delta;
    auto mpc = std::make_unique<CcMpc>(params);
    InputVector u;
    REQUIRE(mpc->step(s, goal_beyond_wall(), {}, boxes, &u) == Status::Ok);
    return mpc;
  };
  const double delta = MpcParams{}.collision_probability;
  const auto off = step(StaticFaceUncertainty::Off, statics, delta);
  const auto current = step(StaticFaceUncertainty::Current, statics, delta);
  const auto propagated = step(StaticFaceUncertainty::Propagated, statics, delta);
  const auto with_map = step(StaticFaceUncertainty::Current, mapped, static_delta);
  const MpcProblem& pb = current->problem();
  REQUIRE(pb.sigma_mav[0].isApprox(Mat3::Identity() * 0.0016));
  REQUIRE(pb.sigma_mav[pb.num_stages].trace() > 2.0 * pb.sigma_mav[0].trace());
  int compared = 0;
  for (int k = 1; k <= pb.num_stages; ++k) {
    const StaticFaces& f0 = off->problem().static_faces[k];
    const StaticFaces& fc = pb.static_faces[k];
    const StaticFaces& fp = propagated->problem().static_faces[k];
    const StaticFaces& fm = with_map->problem().static_faces[k];
    REQUIRE(f0.count == 1);
    REQUIRE(fc.count == 1);
    REQUIRE(fp.count == 1);
    REQUIRE(fm.count == 1);
    const Vec3 n = f0.face[0].normal_w;
    if (!(fc.face[0].normal_w == n && fp.face[0].normal_w == n && fm.face[0].normal_w == n))
      continue;
    ++compared;
    const double c = erfinv(1.0 - 2.0 * delta);
    CHECK(f0.face[0].offset_m - fc.face[0].offset_m ==
          Approx(c * std::sqrt(2.0 * n.dot(pb.sigma_mav[0] * n))).epsilon(1e-12));
    CHECK(f0.face[0].offset_m - fp.face[0].offset_m ==
          Approx(c * std::sqrt(2.0 * n.dot(pb.sigma_mav[k] * n))).epsilon(1e-12));
    CHECK(f0.face[0].offset_m - fm.face[0].offset_m ==
          Approx(erfinv(1.0 - 2.0 * static_delta) *
                 std::sqrt(2.0 * (n.dot(pb.sigma_mav[0] * n) + 0.03 * 0.03)))
              .epsilon(1e-12));
  }
  CHECK(compared >= pb.num_stages / 2);
}

TEST_CASE("without static faces the MPC is bit-identical to the one without statics", "[plan]") {
  MpcParams params;
  StaticBoxList statics;
  SECTION("static obstacles disabled, a wall in the way") {
    params.static_obstacles.enabled = false;
    statics = wall_across_path();
  }
  SECTION("every box beyond the search radius of every stage") {
    StaticBox far;
    far.min_w = Vec3(4.0, 6.0, 0.0);
    far.max_w = Vec3(5.0, 7.0, 3.0);
    statics.push_back(far);
  }
  auto with = std::make_unique<CcMpc>(params);
  auto without = std::make_unique<CcMpc>(params);
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  for (int i = 0; i < 60; ++i) {
    s.t_s = i * params.dt_s;
    const PredictedObstacleList obs = crossing_walker(params, s.t_s);
    InputVector u_with, u_without;
    REQUIRE(with->step(s, goal_ahead(), obs, statics, &u_with) == Status::Ok);
    REQUIRE(without->step(s, goal_ahead(), obs, &u_without) == Status::Ok);
    REQUIRE(with->info().num_static_faces == 0);
    REQUIRE(with->info().qp_rows == without->info().qp_rows);
    REQUIRE(u_with == u_without);
    for (int k = 0; k <= params.num_stages; ++k) REQUIRE(with->plan().x[k] == without->plan().x[k]);
    REQUIRE(with->info().objective == without->info().objective);
    s.x = rk4_step(s.x, u_with, params.dt_s, 6, params.model);
  }
}

TEST_CASE("static faces: no allocation, invalid boxes rejected with no change", "[plan]") {
  auto mpc = std::make_unique<CcMpc>();
  const MpcParams& p = mpc->params();
  StaticBoxList statics = wall_across_path();
  StaticBox cabinet;
  cabinet.min_w = Vec3(1.0, 1.2, 0.0);
  cabinet.max_w = Vec3(1.6, 1.8, 1.2);
  statics.push_back(cabinet);
  const Goal g = goal_ahead();
  MavState s = test::hover_state(Vec3(0.0, 0.0, 1.5));
  int failures = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < 100; ++i) {
      s.t_s = i * p.dt_s;
      InputVector u;
      if (mpc->prepare(s, g, {}, statics) != Status::Ok) ++failures;
      if (mpc->feedback(s, &u) != Status::Ok) ++failures;
      s.x = rk4_step(s.x, u, p.dt_s, 6, p.model);
    }
  });
  REQUIRE(failures == 0);
  REQUIRE(mpc->info().num_static_faces > 0);

  const MpcPlan plan = mpc->plan();
  const MpcProblem problem = mpc->problem();
  StaticBoxList bad = statics;
  SECTION("a NaN corner") { bad[1].max_w.y() = std::numeric_limits<double>::quiet_NaN(); }
  SECTION("an infinite corner") { bad[0].min_w.x() = -std::numeric_limits<double>::infinity(); }
  SECTION("min above max") { bad[1].min_w.z() = 1.3; }
  SECTION("a negative sigma") { bad[0].sigma_m = -0.01; }
  SECTION("a NaN sigma") { bad[1].sigma_m = std::numeric_limits<double>::quiet_NaN(); }
  SECTION("an infinite sigma") { bad[1].sigma_m = std::numeric_limits<double>::infinity(); }
  REQUIRE(validate_static_boxes(bad) == Status::InvalidInput);
  REQUIRE(mpc->prepare(s, g, {}, bad) == Status::InvalidInput);
  for (int k = 0; k <= p.num_stages; ++k) {
    REQUIRE(mpc->plan().x[k] == plan.x[k]);
    REQUIRE(mpc->problem().static_faces[k].count == problem.static_faces[k].count);
    for (int j = 0; j < problem.static_faces[k].count; ++j)
      REQUIRE(mpc->problem().static_faces[k].face[j].offset_m ==
              problem.static_faces[k].face[j].offset_m);
  }
  InputVector u;
  REQUIRE(mpc->feedback(s, &u) == Status::InvalidInput);
  REQUIRE(mpc->info().fallback_kind == FallbackKind::ShiftedPlan);
  REQUIRE(command_within_bounds(u, p.limits));
}

TEST_CASE("static obstacle parameters out of range are rejected", "[plan]") {
  MpcParams p;
  REQUIRE(validate(p) == Status::Ok);
  SECTION("no faces") { p.static_obstacles.faces_per_stage = 0; }
  SECTION("more faces than the capacity") {
    p.static_obstacles.faces_per_stage = kMaxStaticFacesPerStage + 1;
  }
  SECTION("a negative margin") { p.static_obstacles.margin_m = -0.1; }
  SECTION("a zero search radius") { p.static_obstacles.search_radius_m = 0.0; }
  SECTION("a NaN L1 weight") { p.static_obstacles.slack_l1 = std::nan(""); }
  SECTION("a zero quadratic weight") { p.static_obstacles.slack_quadratic = 0.0; }
  SECTION("a zero delta") { p.static_obstacles.collision_probability = 0.0; }
  SECTION("a delta of one half") { p.static_obstacles.collision_probability = 0.5; }
  SECTION("a NaN delta") { p.static_obstacles.collision_probability = std::nan(""); }
  REQUIRE(validate(p) == Status::InvalidInput);
}
