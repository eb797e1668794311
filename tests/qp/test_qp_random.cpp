// Random strictly convex QPs: every returned solution satisfies the KKT conditions to 1e-8
// (scaled), with bounds, equalities and many constraints active at the optimum; the same
// problems capped halfway report their infeasibility (primal_residual) as the data shows it.
#include <catch2/catch.hpp>

#include "qp_test_instance.hpp"
#include "qp_test_support.hpp"

using namespace dodge::qp;
using dodge::qp::test::check_kkt;
using dodge::qp::test::make_random_qp;
using dodge::qp::test::max_violation;
using dodge::qp::test::RandomQpShape;

namespace {

constexpr int kN = dodge::qp::test::kTestQpVars;
constexpr int kM = dodge::qp::test::kTestQpRows;
using Solver = QpSolver<kN, kM>;
using Data = QpData<kN, kM>;

// One problem of a seed-dependent shape (n <= 120, m <= 400).
RandomQpShape shape_for_seed(unsigned seed) {
  std::mt19937 rng(seed * 7919u + 13u);
  RandomQpShape s;
  s.n = 2 + static_cast<int>(rng() % (kN - 1));
  s.m = static_cast<int>(rng() % (kM + 1));
  s.equality_fraction = (rng() % 4 == 0) ? 0.0 : 0.02 * (rng() % 6);
  // Equalities are at most n - 1 and independent with probability 1.
  if (s.equality_fraction * s.m > s.n - 1) s.equality_fraction = 0.5 * (s.n - 1) / std::max(1, s.m);
  s.bounded_fraction = 0.25 * (rng() % 5);
  s.gradient_scale = (rng() % 3 == 0) ? 1.0 : 30.0;
  return s;
}

void solve_seeds(unsigned first, unsigned count) {
  auto data = std::make_unique<Data>();
  auto solver = std::make_unique<Solver>();
  auto capped = std::make_unique<Solver>();
  int total_active = 0, infeasible_capped = 0;
  for (unsigned seed = first; seed < first + count; ++seed) {
    const RandomQpShape shape = shape_for_seed(seed);
    make_random_qp(*data, shape, seed);
    const QpStatus status = solver->solve(*data);
    INFO("seed " << seed << " n " << shape.n << " m " << shape.m << " status "
                 << to_string(status) << " iterations " << solver->info().iterations);
    REQUIRE(status == QpStatus::Solved);
    const auto kkt = check_kkt(*data, solver->solution());
    INFO("stationarity " << kkt.stationarity << " primal " << kkt.primal << " dual sign "
                         << kkt.dual_sign << " complementarity " << kkt.complementarity);
    REQUIRE(kkt.worst() <= 1e-8);
    REQUIRE(solver->info().primal_residual ==
            Approx(max_violation(*data, solver->solution())).margin(1e-12));
    total_active += solver->info().active_bounds + solver->info().active_rows;
    // Stopped halfway, the iterate is not yet feasible: primal_residual is how the caller learns
    // by how much, so it must be the violation the data shows (1e-9 relative: C x summed apart).
    const int needed = solver->info().iterations;
    if (needed < 2) continue;
    capped->settings().max_iterations = needed / 2;
    REQUIRE(capped->solve(*data) == QpStatus::MaxIterations);
    const double violation = max_violation(*data, capped->solution());
    INFO("capped at " << needed / 2 << ": primal_residual " << capped->info().primal_residual
                      << ", violation from the data " << violation);
    REQUIRE(capped->info().primal_residual == Approx(violation).epsilon(1e-9).margin(1e-12));
    if (violation > 1e-6) ++infeasible_capped;
  }
  // The generator must put the optimum on many constraints, or the test proves little.
  REQUIRE(total_active > 5 * static_cast<int>(count));
  // ... and the capped solves must stop at infeasible iterates, or primal_residual went untested.
  REQUIRE(infeasible_capped > static_cast<int>(count) / 2);
}

}  // namespace

TEST_CASE("random QPs: every solution satisfies the KKT conditions (few seeds)", "[qp]") {
  solve_seeds(1, 25);
}

TEST_CASE("random QPs: every solution satisfies the KKT conditions (many seeds)", "[qp][property]") {
  solve_seeds(1000, 120);
}

TEST_CASE("random QPs: KKT conditions hold on hundreds of seeds", "[qp][slow]") {
  solve_seeds(100000, 600);
}

TEST_CASE("a QP whose optimum is interior is the unconstrained minimiser", "[qp]") {
  auto data = std::make_unique<Data>();
  data->n = 3;
  data->m = 1;
  data->H.setZero();
  data->H.topLeftCorner(3, 3) << 4, 1, 0, 1, 3, 0, 0, 0, 2;
  data->g.head(3) << -1, 2, 4;
  data->lb.head(3).setConstant(-100);
  data->ub.head(3).setConstant(100);
  data->C.setZero();
  data->C.row(0).head(3) << 1, 1, 1;
  data->l(0) = -50;
  data->u(0) = 50;
  auto solver_ptr = std::make_unique<Solver>();
  Solver& solver = *solver_ptr;
  REQUIRE(solver.solve(*data) == QpStatus::Solved);
  const Eigen::Vector3d expected = -data->H.topLeftCorner(3, 3).inverse() * data->g.head(3);
  REQUIRE((solver.solution().x.head(3) - expected).norm() < 1e-12);
  REQUIRE(solver.info().iterations == 0);
  REQUIRE(solver.solution().y_bounds.head(3).norm() == 0.0);
}

TEST_CASE("a small QP with known solution and multiplier signs", "[qp]") {
  // min ½(x0² + x1²) - 2 x0 - 2 x1   s.t. x0 + x1 <= 1,  x1 >= 0.8 (bound)
  // Optimum x = (0.2, 0.8): row active at its upper limit, the bound at its lower limit.
  auto data = std::make_unique<Data>();
  data->n = 2;
  data->m = 1;
  data->H.setZero();
  data->H(0, 0) = data->H(1, 1) = 1;
  data->g.head(2) << -2, -2;
  data->lb.head(2) << -INFINITY, 0.8;
  data->ub.head(2) << INFINITY, INFINITY;
  data->C.setZero();
  data->C(0, 0) = data->C(0, 1) = 1;
  data->l(0) = -INFINITY;
  data->u(0) = 1;
  auto solver_ptr = std::make_unique<Solver>();
  Solver& solver = *solver_ptr;
  REQUIRE(solver.solve(*data) == QpStatus::Solved);
  const auto& s = solver.solution();
  CHECK(s.x(0) == Approx(0.2).margin(1e-12));
  CHECK(s.x(1) == Approx(0.8).margin(1e-12));
  // Stationarity: x0 - 2 + y_r = 0 → y_r = 1.8 (> 0 at the upper limit);
  //               x1 - 2 + y_b1 + y_r = 0 → y_b1 = -0.6 (< 0 at the lower bound).
  CHECK(s.y_rows(0) == Approx(1.8).margin(1e-12));
  CHECK(s.y_bounds(1) == Approx(-0.6).margin(1e-12));
  CHECK(s.y_bounds(0) == 0.0);
  CHECK(s.active.rows[0] == ActiveState::AtUpper);
  CHECK(s.active.bounds[1] == ActiveState::AtLower);
  CHECK(s.active.bounds[0] == ActiveState::Inactive);
  CHECK(solver.info().objective == Approx(0.5 * (0.04 + 0.64) - 2.0).epsilon(1e-12));
  CHECK(solver.info().active_bounds == 1);
  CHECK(solver.info().active_rows == 1);
}
