// Against an independent reference: random strictly convex QPs solved by Ipopt (interior point,
// MUMPS) agree with the active-set solver in objective to 1e-6 relative. Host only (the aarch64
// build has no Ipopt).
#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <catch2/catch.hpp>

#include "qp_test_instance.hpp"
#include "qp_test_support.hpp"

using namespace dodge::qp;

namespace {

constexpr int kN = dodge::qp::test::kTestQpVars;
constexpr int kM = dodge::qp::test::kTestQpRows;
using Data = QpData<kN, kM>;

// min ½xᵀHx + gᵀx s.t. lb ≤ x ≤ ub, l ≤ Cx ≤ u, as an Ipopt NLP (dense Jacobian and Hessian).
class QpNlp : public Ipopt::TNLP {
 public:
  explicit QpNlp(const Data& d) : d_(d) {}
  double objective = NAN;
  bool solved = false;

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = d_.n;
    m = d_.m;
    nnz_jac = d_.n * d_.m;
    nnz_h = d_.n * (d_.n + 1) / 2;
    style = C_STYLE;
    return true;
  }
  static double finite(double v) { return v == INFINITY ? 2e19 : v == -INFINITY ? -2e19 : v; }
  bool get_bounds_info(Ipopt::Index n, double* xl, double* xu, Ipopt::Index m, double* gl,
                       double* gu) override {
    for (int i = 0; i < n; ++i) xl[i] = finite(d_.lb(i)), xu[i] = finite(d_.ub(i));
    for (int i = 0; i < m; ++i) gl[i] = finite(d_.l(i)), gu[i] = finite(d_.u(i));
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, double* x, bool, double*, double*, Ipopt::Index,
                          bool, double*) override {
    for (int i = 0; i < n; ++i) x[i] = 0.0;
    return true;
  }
  bool eval_f(Ipopt::Index n, const double* x, bool, double& f) override {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    f = 0.5 * v.dot(d_.H.topLeftCorner(n, n) * v) + d_.g.head(n).dot(v);
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const double* x, bool, double* grad) override {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    Eigen::Map<Eigen::VectorXd>(grad, n) = d_.H.topLeftCorner(n, n) * v + d_.g.head(n);
    return true;
  }
  bool eval_g(Ipopt::Index n, const double* x, bool, Ipopt::Index m, double* g) override {
    Eigen::Map<const Eigen::VectorXd> v(x, n);
    if (m > 0) Eigen::Map<Eigen::VectorXd>(g, m) = d_.C.topLeftCorner(m, n) * v;
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const double*, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, double* values) override {
    int k = 0;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j, ++k) {
        if (values) values[k] = d_.C(i, j);
        else rows[k] = i, cols[k] = j;
      }
    return true;
  }
  bool eval_h(Ipopt::Index n, const double*, bool, double obj_factor, Ipopt::Index, const double*,
              bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols, double* values) override {
    int k = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j, ++k) {
        if (values) values[k] = obj_factor * d_.H(i, j);
        else rows[k] = i, cols[k] = j;
      }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index, const double*, const double*,
                         const double*, Ipopt::Index, const double*, const double*, double f,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solved = status == Ipopt::SUCCESS;
    objective = f;
  }

 private:
  const Data& d_;
};

double ipopt_objective(const Data& d) {
  Ipopt::SmartPtr<QpNlp> nlp = new QpNlp(d);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", 1e-11);
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetStringValue("hessian_constant", "yes");
  app->Options()->SetStringValue("jac_c_constant", "yes");
  app->Options()->SetStringValue("jac_d_constant", "yes");
  app->Options()->SetIntegerValue("max_iter", 500);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);  // Ipopt's own feasibility slack
  REQUIRE(app->Initialize() == Ipopt::Solve_Succeeded);
  app->OptimizeTNLP(nlp);
  REQUIRE(nlp->solved);
  return nlp->objective;
}

void compare(unsigned first, unsigned count) {
  auto data = std::make_unique<Data>();
  auto solver = std::make_unique<QpSolver<kN, kM>>();
  std::mt19937 rng(first);
  for (unsigned seed = first; seed < first + count; ++seed) {
    test::RandomQpShape shape;
    shape.n = 5 + static_cast<int>(rng() % 76);
    shape.m = static_cast<int>(rng() % 201);
    shape.equality_fraction = 0.05;
    if (shape.equality_fraction * shape.m > shape.n - 1) shape.equality_fraction = 0.0;
    shape.gradient_scale = 30.0;
    test::make_random_qp(*data, shape, seed);
    INFO("seed " << seed << " n " << shape.n << " m " << shape.m);
    REQUIRE(solver->solve(*data) == QpStatus::Solved);
    const double ours = solver->info().objective;
    const double theirs = ipopt_objective(*data);
    INFO("active-set " << ours << " Ipopt " << theirs);
    CHECK(std::abs(ours - theirs) <= 1e-6 * std::fmax(1.0, std::abs(theirs)));
  }
}

}  // namespace

TEST_CASE("objectives agree with Ipopt on random QPs", "[qp]") { compare(1, 12); }

TEST_CASE("objectives agree with Ipopt on more random QPs", "[qp][property]") { compare(500, 40); }
