// The Goldfarb–Idnani factorisation (gi_factor.hpp) on its own: with and without bounds that
// enter with the Cholesky factorisation (ordered last), J Jᵀ = H⁻¹ and Jᵀ N = [R; 0] with R
// upper triangular; adds and drops keep both. And the solver's warm start through it: bounds,
// fixed variables and rows in one warm set give the cold start's optimum.
#include <catch2/catch.hpp>

#include <random>

#include "dodge/qp/gi_factor.hpp"
#include "dodge/plan/mpc_qp_solver.hpp"
#include "mpc_like_qp.hpp"
#include "qp_test_instance.hpp"
#include "qp_test_support.hpp"

using namespace dodge::qp;

namespace {

constexpr int kN = 40;
using Factor = GiFactor<kN>;
using Mat = InlineMatrix<kN, kN>;
using Vec = Eigen::Matrix<double, kN, 1>;

void random_spd(Mat& H, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) A(i, j) = normal(rng);
  Eigen::MatrixXd h = A.transpose() * A / n;
  h.diagonal().array() += 0.1;
  H.setZero();
  H.topLeftCorner(n, n) = h;
}

// max |J Jᵀ H - I| and max |Jᵀ N - [R; 0]| over the q active normals (columns of N).
struct FactorError {
  double inverse = 0.0, triangular = 0.0;
};
FactorError factor_error(const Factor& f, const Mat& H, const Eigen::MatrixXd& N) {
  const int n = f.n(), q = f.q();
  const Eigen::MatrixXd J = f.J().topLeftCorner(n, n);
  FactorError e;
  e.inverse = (J * J.transpose() * H.topLeftCorner(n, n) - Eigen::MatrixXd::Identity(n, n))
                  .cwiseAbs()
                  .maxCoeff();
  if (q > 0) {
    Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(n, q);
    expected.topRows(q) = f.R().topLeftCorner(q, q).triangularView<Eigen::Upper>();
    e.triangular = (J.transpose() * N.leftCols(q) - expected).cwiseAbs().maxCoeff();
  }
  return e;
}

}  // namespace

TEST_CASE("GI factorisation: bounds entering with the Cholesky factorisation", "[qp]") {
  const int n = 33;  // not a multiple of the kernels' block sizes
  auto H = std::make_unique<Mat>();
  random_spd(*H, n, 7);
  auto f = std::make_unique<Factor>();

  SECTION("no bound: J = L⁻ᵀ, upper triangular") {
    REQUIRE(f->factorise(*H, n));
    const FactorError e = factor_error(*f, *H, Eigen::MatrixXd(n, 0));
    CHECK(e.inverse < 1e-12);
    const Eigen::MatrixXd J = f->J().topLeftCorner(n, n);
    CHECK(J.triangularView<Eigen::StrictlyLower>().toDenseMatrix().cwiseAbs().maxCoeff() == 0.0);
  }

  SECTION("bounds on scattered variables, both signs, then rows added and a bound dropped") {
    const int vars[] = {5, 0, 32, 17, 18, 9};
    const double signs[] = {1, -1, -1, 1, 1, -1};
    const int count = 6;
    REQUIRE(f->factorise(*H, n, vars, signs, count));
    REQUIRE(f->q() == count);
    Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, count + 2);
    for (int i = 0; i < count; ++i) N(vars[i], i) = signs[i];
    FactorError e = factor_error(*f, *H, N);
    CHECK(e.inverse < 1e-12);
    CHECK(e.triangular < 1e-12);
    // Two dense rows through the Householder update.
    std::mt19937 rng(3);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int r = 0; r < 2; ++r) {
      Vec a = Vec::Zero(), d = Vec::Zero();
      for (int i = 0; i < n; ++i) a(i) = N(i, count + r) = normal(rng);
      f->project_dense(a, d);
      f->add(d);
    }
    REQUIRE(f->q() == count + 2);
    e = factor_error(*f, *H, N);
    CHECK(e.inverse < 1e-12);
    CHECK(e.triangular < 1e-12);
    // Dropping the second bound shifts the later normals left.
    f->drop(1);
    Eigen::MatrixXd M(n, count + 1);
    M << N.leftCols(1), N.rightCols(count);
    e = factor_error(*f, *H, M);
    CHECK(e.inverse < 1e-12);
    CHECK(e.triangular < 1e-12);
  }

  SECTION("the unconstrained minimiser is the same in any variable order") {
    Vec g = Vec::Zero(), x0 = Vec::Zero(), x1 = Vec::Zero();
    for (int i = 0; i < n; ++i) g(i) = std::sin(1.0 + i);
    REQUIRE(f->factorise(*H, n));
    f->unconstrained_minimiser(g, x0);
    const int vars[] = {3, 30, 1};
    const double signs[] = {1, 1, -1};
    REQUIRE(f->factorise(*H, n, vars, signs, 3));
    f->unconstrained_minimiser(g, x1);
    const Eigen::VectorXd residual = H->topLeftCorner(n, n) * x1.head(n) + g.head(n);
    CHECK(residual.cwiseAbs().maxCoeff() < 1e-12);
    CHECK((x0.head(n) - x1.head(n)).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("a warm start with bounds, fixed variables and rows gives the cold start's optimum",
          "[qp]") {
  constexpr int kQN = dodge::qp::test::kTestQpVars, kQM = dodge::qp::test::kTestQpRows;
  auto data = std::make_unique<QpData<kQN, kQM>>();
  dodge::qp::test::RandomQpShape shape;
  shape.n = 50;
  shape.m = 80;
  shape.gradient_scale = 40.0;
  auto solver = std::make_unique<QpSolver<kQN, kQM>>();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    dodge::qp::test::make_random_qp(*data, shape, seed);
    INFO("seed " << seed);
    REQUIRE(solver->solve(*data) == QpStatus::Solved);
    // Fix some variables at their optimal values (still feasible, same optimum), solve cold.
    for (int i = 0; i < 50; i += 11) data->ub(i) = data->lb(i) = solver->solution().x(i);
    REQUIRE(solver->solve(*data) == QpStatus::Solved);
    const double f = solver->info().objective;
    QpActiveSet<kQN, kQM> warm = solver->solution().active;
    // Perturb the optimal set: a few wrong bounds and rows in, a few right ones out.
    for (int i = 1; i < 50; i += 7) {
      if (std::isfinite(data->lb(i))) warm.bounds[i] = ActiveState::AtLower;
    }
    for (int r = 0; r < 80; r += 9) warm.rows[r] = ActiveState::Inactive;
    REQUIRE(solver->solve(*data, &warm) == QpStatus::Solved);
    CHECK(solver->info().objective == Approx(f).epsilon(1e-10));
    CHECK(dodge::qp::test::check_kkt(*data, solver->solution()).worst() <= 1e-8);
  }
}

TEST_CASE("huge finite entries of C are valid input; an infinite one is not", "[qp]") {
  using dodge::qp::test::kTestQpRows;
  using dodge::qp::test::kTestQpVars;
  auto data = std::make_unique<QpData<kTestQpVars, kTestQpRows>>();
  data->n = 2;
  data->m = 1;
  data->H.setZero();
  data->H.topLeftCorner(2, 2).setIdentity();
  data->g.head(2) << -1.0, -1.0;
  data->lb.head(2).setConstant(-INFINITY);
  data->ub.head(2).setConstant(INFINITY);
  data->C(0, 0) = 1e200;  // its square overflows the row norm
  data->l(0) = -INFINITY;
  data->u(0) = 0.0;
  auto solver = std::make_unique<QpSolver<kTestQpVars, kTestQpRows>>();
  CHECK(solver->solve(*data) == QpStatus::Solved);
  data->C(0, 1) = INFINITY;
  CHECK(solver->solve(*data) == QpStatus::InvalidInput);
}

TEST_CASE("prefactorise: the next solve reuses it bit-identically, and notices a changed H",
          "[qp]") {
  constexpr int kQN = dodge::plan::kMaxQpVars, kQM = dodge::plan::kMaxQpRows;  // the MPC's
  using S = QpSolver<kQN, kQM>;
  auto data = std::make_unique<QpData<kQN, kQM>>();
  dodge::qp::bench::MpcLikeScenario scenario(2);
  scenario.build(*data);
  auto plain = std::make_unique<S>(), pre = std::make_unique<S>();
  REQUIRE(plain->solve(*data) == QpStatus::Solved);
  const QpActiveSet<kQN, kQM> warm = plain->solution().active;
  scenario.advance(plain->solution().x.head<4>());
  scenario.build(*data);
  for (const QpActiveSet<kQN, kQM>* start : {static_cast<const QpActiveSet<kQN, kQM>*>(nullptr), &warm}) {
    REQUIRE(plain->solve(*data, start) == QpStatus::Solved);
    REQUIRE(pre->prefactorise(*data, start));
    REQUIRE(pre->solve(*data, start) == QpStatus::Solved);
    const int n = data->n, m = data->m;
    CHECK(pre->solution().x.head(n) == plain->solution().x.head(n));
    CHECK(pre->solution().y_rows.head(m) == plain->solution().y_rows.head(m));
    CHECK(pre->info().iterations == plain->info().iterations);
  }
  // H changed after prefactorise: the solve must factorise the new H.
  REQUIRE(pre->prefactorise(*data, &warm));
  for (int i = 0; i < 20; ++i) data->H(i, i) *= 3.0;
  REQUIRE(pre->solve(*data, &warm) == QpStatus::Solved);
  REQUIRE(plain->solve(*data, &warm) == QpStatus::Solved);
  CHECK(pre->solution().x.head(data->n) == plain->solution().x.head(data->n));
  CHECK(dodge::qp::test::check_kkt(*data, pre->solution()).worst() <= 1e-8);
  // A different warm start (other bounds) after prefactorise: the same.
  REQUIRE(pre->prefactorise(*data, &warm));
  REQUIRE(pre->solve(*data) == QpStatus::Solved);
  REQUIRE(plain->solve(*data) == QpStatus::Solved);
  CHECK(pre->solution().x.head(data->n) == plain->solution().x.head(data->n));
}
