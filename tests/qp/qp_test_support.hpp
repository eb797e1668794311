#pragma once
// Shared by the QP tests: random strictly convex QPs with a known feasible point, and an
// independent check of the KKT conditions of a returned solution.
#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include <Eigen/Dense>

#include "dodge/qp/qp_solver.hpp"

namespace dodge::qp::test {

struct RandomQpShape {
  int n = 20;
  int m = 30;
  double equality_fraction = 0.1;  // rows with l == u
  double one_sided_fraction = 0.3; // rows with one infinite side
  double bounded_fraction = 0.7;   // variables with finite bounds
  double gradient_scale = 10.0;    // large g pushes the optimum onto many constraints
};

// H = AᵀA/n + 0.1 I (strictly convex), C Gaussian, limits around C x_f for a feasible x_f so that
// the problem is feasible; equalities pass through x_f.
template <int NMax, int MMax>
void make_random_qp(QpData<NMax, MMax>& d, const RandomQpShape& shape, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = shape.n, m = shape.m;
  d.n = n;
  d.m = m;
  d.H.setZero();
  d.C.setZero();
  Eigen::Matrix<double, NMax, 1> xf = Eigen::Matrix<double, NMax, 1>::Zero();
  for (int i = 0; i < n; ++i) xf(i) = normal(rng);
  {
    Eigen::MatrixXd A(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) A(i, j) = normal(rng);
    Eigen::MatrixXd H = A.transpose() * A / n;
    H.diagonal().array() += 0.1;
    d.H.topLeftCorner(n, n) = H;
  }
  for (int i = 0; i < n; ++i) d.g(i) = shape.gradient_scale * normal(rng);
  for (int i = 0; i < n; ++i) {
    if (uniform(rng) < shape.bounded_fraction) {
      d.lb(i) = xf(i) - uniform(rng);
      d.ub(i) = xf(i) + uniform(rng);
    } else {
      d.lb(i) = -INFINITY;
      d.ub(i) = INFINITY;
    }
  }
  for (int r = 0; r < m; ++r) {
    double v = 0.0;
    for (int j = 0; j < n; ++j) {
      d.C(r, j) = normal(rng);
      v += d.C(r, j) * xf(j);
    }
    const double kind = uniform(rng);
    if (kind < shape.equality_fraction) {
      d.l(r) = d.u(r) = v;
    } else if (kind < shape.equality_fraction + shape.one_sided_fraction) {
      if (uniform(rng) < 0.5) {
        d.l(r) = v - uniform(rng);
        d.u(r) = INFINITY;
      } else {
        d.l(r) = -INFINITY;
        d.u(r) = v + uniform(rng);
      }
    } else {
      d.l(r) = v - uniform(rng);
      d.u(r) = v + uniform(rng);
    }
  }
}

struct KktReport {
  double stationarity = 0.0;     // ‖Hx + g + y_b + Cᵀy_r‖∞ / (1 + max norm of its terms)
  double primal = 0.0;           // max violation / (1 + max |limit| or |value|)
  double dual_sign = 0.0;        // largest multiplier of the wrong sign, scaled
  double complementarity = 0.0;  // largest |y| · slack, scaled
  double worst() const {
    return std::max(std::max(stationarity, primal), std::max(dual_sign, complementarity));
  }
};

// The KKT conditions, computed from the data and the returned solution only (independent of the
// solver's own bookkeeping).
template <int NMax, int MMax>
KktReport check_kkt(const QpData<NMax, MMax>& d, const QpSolution<NMax, MMax>& s) {
  const int n = d.n, m = d.m;
  const Eigen::VectorXd x = s.x.head(n);
  const Eigen::VectorXd yb = s.y_bounds.head(n);
  const Eigen::VectorXd yr = s.y_rows.head(m);
  const Eigen::MatrixXd H = d.H.topLeftCorner(n, n);
  const Eigen::MatrixXd C = d.C.topLeftCorner(m, n);
  const Eigen::VectorXd hx = H * x, cty = C.transpose() * yr;
  const Eigen::VectorXd g = d.g.head(n);
  const Eigen::VectorXd cx = C * x;
  KktReport k;
  const double scale = 1.0 + std::max({hx.lpNorm<Eigen::Infinity>(), g.lpNorm<Eigen::Infinity>(),
                                       cty.lpNorm<Eigen::Infinity>(),
                                       yb.lpNorm<Eigen::Infinity>()});
  k.stationarity = (hx + g + yb + cty).lpNorm<Eigen::Infinity>() / scale;
  const double yscale = 1.0 + std::max(yb.lpNorm<Eigen::Infinity>(), yr.lpNorm<Eigen::Infinity>());
  auto check = [&](double v, double lo, double hi, double y) {
    const double vs = 1.0 + std::abs(v);
    if (lo > -INFINITY) k.primal = std::max(k.primal, (lo - v) / (vs + std::abs(lo)));
    if (hi < INFINITY) k.primal = std::max(k.primal, (v - hi) / (vs + std::abs(hi)));
    // y < 0 needs a finite lower limit that holds with equality; y > 0 the upper.
    if (y < 0.0) {
      if (lo == -INFINITY) k.dual_sign = std::max(k.dual_sign, -y / yscale);
      else k.complementarity = std::max(k.complementarity, -y * (v - lo) / (yscale * (vs + std::abs(lo))));
    }
    if (y > 0.0) {
      if (hi == INFINITY) k.dual_sign = std::max(k.dual_sign, y / yscale);
      else k.complementarity = std::max(k.complementarity, y * (hi - v) / (yscale * (vs + std::abs(hi))));
    }
  };
  for (int i = 0; i < n; ++i) check(x(i), d.lb(i), d.ub(i), yb(i));
  for (int i = 0; i < m; ++i) check(cx(i), d.l(i), d.u(i), yr(i));
  return k;
}

// The largest violation of lb <= x <= ub and l <= Cx <= u, unscaled (QpInfo::primal_residual's
// definition), from the data and x only.
template <int NMax, int MMax>
double max_violation(const QpData<NMax, MMax>& d, const QpSolution<NMax, MMax>& s) {
  const Eigen::VectorXd x = s.x.head(d.n);
  const Eigen::VectorXd cx = d.C.topLeftCorner(d.m, d.n) * x;
  double v = 0.0;
  for (int i = 0; i < d.n; ++i) v = std::max({v, d.lb(i) - x(i), x(i) - d.ub(i)});
  for (int i = 0; i < d.m; ++i) v = std::max({v, d.l(i) - cx(i), cx(i) - d.u(i)});
  return v;
}

template <int NMax, int MMax>
double objective(const QpData<NMax, MMax>& d, const Eigen::VectorXd& x) {
  const int n = d.n;
  const Eigen::MatrixXd H = d.H.topLeftCorner(n, n);
  return 0.5 * x.dot(H * x) + d.g.head(n).dot(x);
}

}  // namespace dodge::qp::test
