// Degenerate, infeasible and invalid problems; the iteration cap; no allocation; bit-identical
// repeats.
#include <catch2/catch.hpp>

#include "dodge/plan/mpc_qp_solver.hpp"
#include "mpc_like_qp.hpp"
#include "qp_test_instance.hpp"
#include "qp_test_support.hpp"
#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"

using namespace dodge::qp;
using dodge::qp::test::check_kkt;

namespace {

constexpr int kN = dodge::plan::kMaxQpVars;  // the MPC's instance (compiled once in core)
constexpr int kM = dodge::plan::kMaxQpRows;
using Solver = QpSolver<kN, kM>;
using Data = QpData<kN, kM>;

// min ½‖x - target‖² over the given sizes, all bounds infinite, no rows yet.
std::unique_ptr<Data> distance_qp(int n, double target) {
  auto d = std::make_unique<Data>();
  d->n = n;
  d->m = 0;
  d->H.setZero();
  d->H.topLeftCorner(n, n).setIdentity();
  d->g.head(n).setConstant(-target);
  d->lb.setConstant(-INFINITY);
  d->ub.setConstant(INFINITY);
  d->C.setZero();
  return d;
}

void add_row(Data& d, std::initializer_list<double> a, double lo, double hi) {
  int j = 0;
  for (double v : a) d.C(d.m, j++) = v;
  d.l(d.m) = lo;
  d.u(d.m) = hi;
  ++d.m;
}

}  // namespace

TEST_CASE("duplicated rows give the same answer as one copy", "[qp]") {
  auto once = distance_qp(3, 1.0);
  add_row(*once, {1, 1, 1}, -INFINITY, 1.0);
  add_row(*once, {1, -1, 0}, 0.5, INFINITY);
  auto thrice = std::make_unique<Data>(*once);
  for (int k = 0; k < 2; ++k) {
    add_row(*thrice, {1, 1, 1}, -INFINITY, 1.0);
    add_row(*thrice, {1, -1, 0}, 0.5, INFINITY);
  }
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*once) == QpStatus::Solved);
  const Eigen::Vector3d x_once = solver->solution().x.head<3>();
  const double f_once = solver->info().objective;
  REQUIRE(solver->solve(*thrice) == QpStatus::Solved);
  CHECK((solver->solution().x.head<3>() - x_once).norm() < 1e-12);
  CHECK(solver->info().objective == Approx(f_once).epsilon(1e-12));
  CHECK(check_kkt(*thrice, solver->solution()).worst() < 1e-12);
  // A duplicate cannot enter with its twin: the active set holds independent constraints only.
  CHECK(solver->info().active_rows == 2);
}

TEST_CASE("many constraints active at one vertex: zero-length steps, no cycling", "[qp]") {
  // 40 rows through the vertex x = (1, 1, 1, 1), all pushing the same way; the target is beyond
  // the vertex so that it is the optimum and many rows are weakly active.
  auto d = distance_qp(4, 3.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uni(0.1, 1.0);
  for (int r = 0; r < 40; ++r) {
    const double a0 = uni(rng), a1 = uni(rng), a2 = uni(rng), a3 = uni(rng);
    add_row(*d, {a0, a1, a2, a3}, -INFINITY, a0 + a1 + a2 + a3);
  }
  for (int i = 0; i < 4; ++i) d->ub(i) = 1.0;  // the bounds meet there too
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*d) == QpStatus::Solved);
  CHECK((solver->solution().x.head<4>() - Eigen::Vector4d::Ones()).norm() < 1e-12);
  CHECK(check_kkt(*d, solver->solution()).worst() < 1e-10);
  CHECK(solver->info().iterations < 100);
}

TEST_CASE("a zero-length step drops a constraint with a zero multiplier", "[qp]") {
  // min ½‖x - (1, 0)‖² s.t. x0 <= 0 (bound), x0 + x1 <= 0 (row), x1 <= -0.5 (bound).
  // Warm-started from {x0 <= 0, x0 + x1 <= 0}: at x = (0, 0) the row is weakly active (its
  // multiplier is 0). Adding x1 <= -0.5 must first drop the row with a step of length zero, then
  // reach the optimum (0, -0.5).
  auto d = distance_qp(2, 0.0);
  d->g.head(2) << -1.0, 0.0;
  d->ub(0) = 0.0;
  d->ub(1) = -0.5;
  add_row(*d, {1, 1}, -INFINITY, 0.0);
  QpActiveSet<kN, kM> warm;
  warm.bounds[0] = ActiveState::AtUpper;
  warm.rows[0] = ActiveState::AtUpper;
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*d, &warm) == QpStatus::Solved);
  CHECK(solver->info().warm_start_kept == 2);
  CHECK(solver->info().zero_steps >= 1);
  CHECK(solver->solution().x(0) == Approx(0.0).margin(1e-14));
  CHECK(solver->solution().x(1) == Approx(-0.5).margin(1e-14));
  CHECK(solver->solution().y_bounds(0) == Approx(1.0).epsilon(1e-14));
  CHECK(solver->solution().y_bounds(1) == Approx(0.5).epsilon(1e-14));
  CHECK(solver->solution().active.rows[0] == ActiveState::Inactive);
  CHECK(check_kkt(*d, solver->solution()).worst() < 1e-12);
  // Cold, the same answer.
  REQUIRE(solver->solve(*d) == QpStatus::Solved);
  CHECK(solver->solution().x(1) == Approx(-0.5).margin(1e-14));
}

TEST_CASE("degenerate random problems: duplicated active rows", "[qp][property]") {
  auto data = std::make_unique<Data>();
  auto solver = std::make_unique<Solver>();
  for (unsigned seed = 1; seed <= 40; ++seed) {
    dodge::qp::test::RandomQpShape shape;
    shape.n = 30;
    shape.m = 60;
    shape.gradient_scale = 30.0;
    dodge::qp::test::make_random_qp(*data, shape, seed);
    // Duplicate the first 30 rows (some scaled) into rows 60..89: same sets, dependent normals.
    for (int r = 0; r < 30; ++r) {
      const double s = (r % 3 == 0) ? 2.0 : 1.0;
      data->C.row(60 + r) = s * data->C.row(r);
      data->l(60 + r) = s * data->l(r);
      data->u(60 + r) = s * data->u(r);
    }
    data->m = 90;
    INFO("seed " << seed);
    REQUIRE(solver->solve(*data) == QpStatus::Solved);
    REQUIRE(check_kkt(*data, solver->solution()).worst() <= 1e-8);
  }
}

TEST_CASE("infeasible problems are reported as PrimalInfeasible", "[qp]") {
  auto solver = std::make_unique<Solver>();
  SECTION("a row beyond the bounds") {
    auto d = distance_qp(2, 0.0);
    d->lb.head(2).setZero();
    d->ub.head(2).setOnes();
    add_row(*d, {1, 1}, 3.0, INFINITY);
    CHECK(solver->solve(*d) == QpStatus::PrimalInfeasible);
  }
  SECTION("inconsistent equalities") {
    auto d = distance_qp(3, 0.0);
    add_row(*d, {1, 1, 0}, 1.0, 1.0);
    add_row(*d, {2, 2, 0}, 4.0, 4.0);
    CHECK(solver->solve(*d) == QpStatus::PrimalInfeasible);
  }
  SECTION("two rows that exclude each other") {
    auto d = distance_qp(3, 5.0);
    add_row(*d, {1, 2, 3}, 2.0, INFINITY);
    add_row(*d, {-1, -2, -3}, -1.0, INFINITY);
    CHECK(solver->solve(*d) == QpStatus::PrimalInfeasible);
  }
  SECTION("a random feasible problem made infeasible by one pair of rows") {
    auto d = std::make_unique<Data>();
    dodge::qp::test::RandomQpShape shape;
    shape.n = 40;
    shape.m = 100;
    dodge::qp::test::make_random_qp(*d, shape, 3);
    REQUIRE(solver->solve(*d) == QpStatus::Solved);
    d->C.row(100) = d->C.row(7) + d->C.row(8);
    d->l(100) = -INFINITY;
    d->u(100) = d->C.row(7).head(40).dot(solver->solution().x.head(40)) - 50.0;
    d->C.row(101) = d->C.row(7) + d->C.row(8);
    d->l(101) = d->u(100) + 1.0;
    d->u(101) = INFINITY;
    d->m = 102;
    CHECK(solver->solve(*d) == QpStatus::PrimalInfeasible);
  }
  SECTION("a dependent equality that is consistent is fine") {
    auto d = distance_qp(3, 0.0);
    add_row(*d, {1, 1, 0}, 1.0, 1.0);
    add_row(*d, {2, 2, 0}, 2.0, 2.0);
    REQUIRE(solver->solve(*d) == QpStatus::Solved);
    CHECK(solver->solution().x(0) == Approx(0.5).epsilon(1e-12));
    CHECK(check_kkt(*d, solver->solution()).worst() < 1e-12);
  }
}

TEST_CASE("invalid data is rejected with InvalidInput and changes nothing", "[qp]") {
  auto good = distance_qp(3, 1.0);
  add_row(*good, {1, 1, 1}, -INFINITY, 1.0);
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*good) == QpStatus::Solved);
  const Eigen::Vector3d x = solver->solution().x.head<3>();
  auto bad = std::make_unique<Data>(*good);
  auto expect_invalid = [&](const Data& d, const QpActiveSet<kN, kM>* warm = nullptr) {
    CHECK(solver->solve(d, warm) == QpStatus::InvalidInput);
    CHECK(solver->info().status == QpStatus::InvalidInput);
    CHECK(solver->solution().x.head<3>() == x);
    CHECK(solver->solution().active.rows[0] == ActiveState::AtUpper);
  };
  SECTION("NaN in H") { bad->H(1, 1) = NAN; expect_invalid(*bad); }
  SECTION("infinity in g") { bad->g(2) = INFINITY; expect_invalid(*bad); }
  SECTION("NaN in C") { bad->C(0, 1) = NAN; expect_invalid(*bad); }
  SECTION("NaN in a limit") { bad->l(0) = NAN; expect_invalid(*bad); }
  SECTION("NaN in a bound") { bad->lb(0) = NAN; expect_invalid(*bad); }
  SECTION("lb > ub") { bad->lb(0) = 2; bad->ub(0) = 1; expect_invalid(*bad); }
  SECTION("l > u") { bad->l(0) = 2; bad->u(0) = 1; expect_invalid(*bad); }
  SECTION("lower limit +inf") { bad->lb(1) = INFINITY; bad->ub(1) = INFINITY; expect_invalid(*bad); }
  SECTION("H not symmetric") { bad->H(0, 1) = 0.5; expect_invalid(*bad); }
  SECTION("n = 0") { bad->n = 0; expect_invalid(*bad); }
  SECTION("n above capacity") { bad->n = kN + 1; expect_invalid(*bad); }
  SECTION("m above capacity") { bad->m = kM + 1; expect_invalid(*bad); }
  SECTION("negative m") { bad->m = -1; expect_invalid(*bad); }
  SECTION("a warm start with an undefined state") {
    QpActiveSet<kN, kM> warm;
    warm.rows[0] = static_cast<ActiveState>(7);
    expect_invalid(*good, &warm);
  }
}

TEST_CASE("H that is not positive definite is a NumericalFailure", "[qp]") {
  auto d = distance_qp(3, 1.0);
  d->H(2, 2) = -1.0;
  auto solver = std::make_unique<Solver>();
  CHECK(solver->solve(*d) == QpStatus::NumericalFailure);
  d->H(2, 2) = 0.0;  // singular
  CHECK(solver->solve(*d) == QpStatus::NumericalFailure);
}

TEST_CASE("the iteration cap stops with MaxIterations, a dual-feasible iterate and honest residuals",
          "[qp]") {
  auto data = std::make_unique<Data>();
  dodge::qp::bench::MpcLikeScenario scenario(1);
  scenario.build(*data);
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*data) == QpStatus::Solved);
  const int needed = solver->info().iterations;
  REQUIRE(needed > 10);
  for (int cap : {0, 1, 5, needed / 2, needed - 1}) {
    solver->settings().max_iterations = cap;
    INFO("cap " << cap);
    REQUIRE(solver->solve(*data) == QpStatus::MaxIterations);
    CHECK(solver->info().iterations <= cap);
    CHECK(solver->info().primal_residual > solver->settings().primal_tolerance);
    const auto kkt = check_kkt(*data, solver->solution());
    CHECK(kkt.stationarity < 1e-8);  // a dual method's iterate is dual feasible ...
    CHECK(kkt.dual_sign == 0.0);
    CHECK(kkt.primal > 0.0);         // ... but not yet primal feasible
    CHECK(solver->solution().x.head(data->n).allFinite());
  }
  solver->settings().max_iterations = needed;
  CHECK(solver->solve(*data) == QpStatus::Solved);
}

TEST_CASE("fixed variables, one-sided and free rows, equality-only problems", "[qp]") {
  auto d = distance_qp(4, 2.0);
  d->lb(1) = d->ub(1) = 0.5;                  // fixed
  add_row(*d, {1, 0, 1, 0}, 1.0, 1.0);        // equality
  add_row(*d, {0, 0, 0, 1}, -INFINITY, INFINITY);  // free row
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*d) == QpStatus::Solved);
  const auto& s = solver->solution();
  CHECK(s.x(1) == 0.5);
  CHECK(s.x(0) == Approx(0.5).epsilon(1e-14));
  CHECK(s.x(2) == Approx(0.5).epsilon(1e-14));
  CHECK(s.x(3) == Approx(2.0).epsilon(1e-14));
  CHECK(s.y_rows(1) == 0.0);
  CHECK(check_kkt(*d, s).worst() < 1e-14);
}

TEST_CASE("any warm start gives the cold start's answer", "[qp]") {
  auto data = std::make_unique<Data>();
  dodge::qp::test::RandomQpShape shape;
  shape.n = 30;
  shape.m = 80;
  shape.gradient_scale = 30.0;
  dodge::qp::test::make_random_qp(*data, shape, 11);
  auto solver = std::make_unique<Solver>();
  REQUIRE(solver->solve(*data) == QpStatus::Solved);
  const double f = solver->info().objective;
  const QpActiveSet<kN, kM> optimal = solver->solution().active;
  REQUIRE(solver->solve(*data, &optimal) == QpStatus::Solved);
  CHECK(solver->info().iterations == 0);  // the optimal set needs no iteration
  CHECK(solver->info().objective == Approx(f).epsilon(1e-12));
  QpActiveSet<kN, kM> everything;  // every constraint at one side, most of them wrong
  for (int i = 0; i < kN; ++i) everything.bounds[i] = i % 2 ? ActiveState::AtUpper : ActiveState::AtLower;
  for (int i = 0; i < kM; ++i) everything.rows[i] = i % 3 ? ActiveState::AtLower : ActiveState::AtUpper;
  REQUIRE(solver->solve(*data, &everything) == QpStatus::Solved);
  CHECK(solver->info().objective == Approx(f).epsilon(1e-12));
  CHECK(solver->info().warm_start_dropped > 0);
  CHECK(check_kkt(*data, solver->solution()).worst() <= 1e-8);
  QpActiveSet<kN, kM> cleared = optimal;
  cleared.clear();
  REQUIRE(solver->solve(*data, &cleared) == QpStatus::Solved);
  CHECK(solver->info().warm_start_kept == 0);
  CHECK(solver->info().objective == Approx(f).epsilon(1e-12));
}

TEST_CASE("solving allocates nothing, cold or warm", "[qp]") {
  auto data = std::make_unique<Data>();
  dodge::qp::bench::MpcLikeScenario scenario(3);
  scenario.build(*data);
  auto solver = std::make_unique<Solver>();
  QpStatus cold = QpStatus::InvalidInput, warm = QpStatus::InvalidInput;
  auto warm_set = std::make_unique<QpActiveSet<kN, kM>>();
  REQUIRE_NO_ALLOCATIONS({
    cold = solver->solve(*data);
    *warm_set = solver->solution().active;
    warm = solver->solve(*data, warm_set.get());
  });
  CHECK(cold == QpStatus::Solved);
  CHECK(warm == QpStatus::Solved);
}

TEST_CASE("identical input gives bit-identical output", "[qp]") {
  auto run = [](dodge::test::ByteRecorder& rec) {
    auto data = std::make_unique<Data>();
    dodge::qp::bench::MpcLikeScenario scenario(4);
    auto solver = std::make_unique<Solver>();
    for (int step = 0; step < 3; ++step) {
      scenario.build(*data);
      const QpActiveSet<kN, kM> warm = solver->solution().active;
      solver->solve(*data, step ? &warm : nullptr);
      const auto& s = solver->solution();
      rec.add(s.x.head(data->n));
      rec.add(s.y_bounds.head(data->n));
      rec.add(s.y_rows.head(data->m));
      for (int i = 0; i < data->m; ++i) rec.add(s.active.rows[i]);
      rec.add(solver->info().iterations);
      rec.add(solver->info().objective);
      scenario.advance(s.x.head<4>());
    }
  };
  REQUIRE_DETERMINISTIC(run);
}
