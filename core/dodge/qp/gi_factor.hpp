#pragma once
// The factorisation of Goldfarb and Idnani's dual active-set method (Math. Programming 27, 1983):
// with H = L Lᵀ and the normals N of the q active constraints,
//   J = L⁻ᵀ Q,   Jᵀ N = [R; 0],   R upper triangular (q x q),
// so that H⁻¹ = J Jᵀ, the primal step along a new normal n is z = J₂ J₂ᵀ n and the dual step is
// r = R⁻¹ J₁ᵀ n (J₁ = first q columns of J, J₂ the rest). Adding or dropping a constraint is a
// Householder reflection (add) or a sequence of Givens rotations (drop) on J and R: O(n²) work,
// never a refactorisation.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Householder>

#include "dodge/qp/dense_kernels.hpp"
#include "dodge/qp/inline_matrix.hpp"

namespace dodge::qp {

template <int NMax>
class GiFactor {
 public:
  using Vec = Eigen::Matrix<double, NMax, 1>;
  using Mat = InlineMatrix<NMax, NMax>;

  // Cholesky of H (top-left n x n) and J with no constraint active, or, when count > 0, with the
  // bounds sign[i] · x_{var[i]} >= · (i < count, distinct variables) already active as
  // constraints 0..count-1. Why: a bound's normal is a unit vector, so if its variable is ordered
  // last in the Cholesky factorisation P H Pᵀ = L Lᵀ, the row of J = Pᵀ L⁻ᵀ for it is zero left
  // of its own column: the factorisation of the active bounds comes out of L⁻ᵀ for free (no
  // Householder reflection per bound). With var[i] at position n-1-i and J's columns reordered
  // as [L⁻ᵀ's columns n-1, n-2, .., n-count | 0, 1, .., n-count-1], Jᵀ N_bounds = [R; 0] with
  //   R(r, i) = sign[i] · L⁻ᵀ(n-1-i, n-1-r),   r <= i,
  // upper triangular. False when a pivot is not positive or lost all but ~14 digits (H not
  // numerically positive definite).
  bool factorise(const Mat& H, int n, const int* var = nullptr, const double* sign = nullptr,
                 int count = 0) {
    n_ = n;
    q_ = 0;
    // perm_[a]: the variable at Cholesky position a (the free ones in order, then var reversed).
    for (int i = 0; i < n; ++i) position_of_[i] = 0;
    for (int i = 0; i < count; ++i) position_of_[var[i]] = -1;
    int a = 0;
    for (int i = 0; i < n; ++i)
      if (position_of_[i] == 0) perm_[a++] = i;
    for (int i = 0; i < count; ++i) perm_[n - 1 - i] = var[i];
    for (int p = 0; p < n; ++p) position_of_[perm_[p]] = p;
    // L's lower triangle = P H Pᵀ, then factorised in place.
    for (int b = 0; b < n; ++b) {
      const double* h = &H(0, perm_[b]);
      double* l = &L_(0, b);
      for (int p = b; p < n; ++p) l[p] = h[perm_[p]];
      tmp_(b) = std::abs(l[b]);
    }
    if (kernels::cholesky_lower(&L_(0, 0), kLd, n, tmp_.data(), kPivotFloor, work_.data()) >= 0)
      return false;
    // Row a of L⁻ᵀ is column a of L⁻¹: computed contiguously, stored into row perm_[a] of J.
    const int first_bound = n - count;
    for (int p = 0; p < n; ++p) column_of_[p] = p >= first_bound ? n - 1 - p : count + p;
    for (int p = 0; p < n; ++p) {
      kernels::lower_inverse_column(&L_(0, 0), kLd, n, p, work_.data());
      double* row = &J_(perm_[p], 0);
      for (int b = 0; b < p; ++b) row[static_cast<long>(column_of_[b]) * kLd] = 0.0;
      for (int b = p; b < n; ++b) row[static_cast<long>(column_of_[b]) * kLd] = work_(b);
    }
    for (int i = 0; i < count; ++i) {
      // Jᵀ(sign · e_var) is row var of J times sign: nonzero in columns 0..i only.
      for (int r = 0; r <= i; ++r) R_(r, i) = sign[i] * J_(var[i], r);
    }
    q_ = count;
    return true;
  }

  int n() const { return n_; }
  int q() const { return q_; }
  const Mat& J() const { return J_; }
  const Mat& R() const { return R_; }

  // x = -H⁻¹ g, by the triangular factor (more accurate than J Jᵀ after rotations).
  void unconstrained_minimiser(const Vec& g, Vec& x) {
    for (int p = 0; p < n_; ++p) tmp_(p) = -g(perm_[p]);
    L_.topLeftCorner(n_, n_).template triangularView<Eigen::Lower>().solveInPlace(tmp_.head(n_));
    L_.topLeftCorner(n_, n_).transpose().template triangularView<Eigen::Upper>().solveInPlace(
        tmp_.head(n_));
    for (int p = 0; p < n_; ++p) x(perm_[p]) = tmp_(p);
  }

  // d = Jᵀ a for a dense normal a.
  void project_dense(const Vec& a, Vec& d) const {
    d.head(n_).noalias() = J_.topLeftCorner(n_, n_).transpose() * a.head(n_);
  }
  // d = Jᵀ (sign · e_i): row i of J, for a bound.
  void project_unit(int i, double sign, Vec& d) const {
    d.head(n_) = sign * J_.row(i).head(n_).transpose();
  }
  // ‖d₂‖ and ‖d‖ decide linear dependence of the new normal on the active ones.
  double tail_norm(const Vec& d) const { return d.segment(q_, n_ - q_).norm(); }

  // z = J₂ d₂ (primal step direction) and r = R⁻¹ d₁ (dual step direction).
  void primal_direction(const Vec& d, Vec& z) const {
    for (int r = 0; r < n_; ++r) z(r) = 0.0;
    kernels::add_matvec(z.data(), &J_(0, q_), kLd, n_, d.data() + q_, n_ - q_);
  }
  void dual_direction(const Vec& d, Vec& r) const {
    r.head(q_) = d.head(q_);
    R_.topLeftCorner(q_, q_).template triangularView<Eigen::Upper>().solveInPlace(r.head(q_));
  }

  // Appends the constraint whose projected normal is d (destroyed): one Householder reflection
  // P = I - tau v vᵀ of J's last n - q columns zeroes d below entry q (4n(n-q) flops, fewer
  // than Givens' 6n(n-q)), and d's head becomes R's new column. The caller has checked
  // independence. z, when given, is J₂d₂ for this d (the main loop's primal direction): since
  // v = (d₂ - beta e₁) / (d₂[0] - beta), J₂v = (z - beta J(:, q)) / (d₂[0] - beta) costs O(n)
  // instead of a second n x (n - q) product.
  void add(Vec& d, const Vec* z = nullptr) {
    const int k = n_ - q_;
    if (k > 1) {
      double tau, beta;
      const double c0 = d(q_);
      d.segment(q_, k).makeHouseholderInPlace(tau, beta);
      if (tau != 0.0) {  // tau = 0: the tail was already zero, P = I
        double* jq = &J_(0, q_);
        double* w = tmp_.data();
        if (z) {
          const double scale = 1.0 / (c0 - beta);
          for (int r = 0; r < n_; ++r) w[r] = (z->coeff(r) - beta * jq[r]) * scale;
        } else {
          for (int r = 0; r < n_; ++r) w[r] = jq[r];
          kernels::add_matvec(w, jq + kLd, kLd, n_, d.data() + q_ + 1, k - 1);
        }
        // J₂ -= (tau J₂v) vᵀ, v = [1; essential part in d(q+1..)].
        for (int r = 0; r < n_; ++r) w[r] *= tau;
        for (int r = 0; r < n_; ++r) jq[r] -= w[r];
        kernels::subtract_outer(jq + kLd, kLd, n_, w, d.data() + q_ + 1, k - 1);
      }
      d(q_) = beta;
    }
    R_.col(q_).head(q_ + 1) = d.head(q_ + 1);
    ++q_;
  }

  // Removes active constraint l (0 <= l < q): R loses column l, and rotations of rows l.. bring
  // the Hessenberg remainder back to triangular form. A projected normal d = Jᵀn (if given) is
  // rotated along, so it stays Jᵀn for the new J.
  void drop(int l, Vec* d = nullptr) {
    for (int k = l; k < q_ - 1; ++k) R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    for (int j = l; j < q_ - 1; ++j) {
      double c, s;
      const double h = givens(R_(j, j), R_(j + 1, j), c, s);
      R_(j, j) = h;
      R_(j + 1, j) = 0.0;
      for (int k = j + 1; k < q_ - 1; ++k) {
        const double a = R_(j, k), b = R_(j + 1, k);
        R_(j, k) = c * a + s * b;
        R_(j + 1, k) = c * b - s * a;
      }
      rotate_columns(j, j + 1, c, s);
      if (d) {
        const double a = (*d)(j), b = (*d)(j + 1);
        (*d)(j) = c * a + s * b;
        (*d)(j + 1) = c * b - s * a;
      }
    }
    --q_;
  }

 private:
  static constexpr double kPivotFloor = 1e-14;

  // c, s with [c s; -s c] [a; b] = [h; 0]; h = hypot(a, b) without overflow.
  static double givens(double a, double b, double& c, double& s) {
    const double aa = std::abs(a), ab = std::abs(b);
    if (ab == 0.0 && aa == 0.0) {
      c = 1.0;
      s = 0.0;
      return 0.0;
    }
    double h;
    if (aa >= ab) {
      const double t = b / a;
      h = aa * std::sqrt(1.0 + t * t);
    } else {
      const double t = a / b;
      h = ab * std::sqrt(1.0 + t * t);
    }
    c = a / h;
    s = b / h;
    return h;
  }

  // (J_a, J_b) <- (c J_a + s J_b, c J_b - s J_a), on contiguous columns.
  void rotate_columns(int a, int b, double c, double s) {
    double* __restrict ja = &J_(0, a);
    double* __restrict jb = &J_(0, b);
    for (int r = 0; r < n_; ++r) {
      const double x = ja[r], y = jb[r];
      ja[r] = c * x + s * y;
      jb[r] = c * y - s * x;
    }
  }

  static constexpr int kLd = NMax;  // leading dimension of the InlineMatrix storage

  int n_ = 0, q_ = 0;
  Mat L_, J_, R_;
  Vec tmp_ = Vec::Zero(), work_ = Vec::Zero();
  int perm_[NMax] = {}, position_of_[NMax] = {}, column_of_[NMax] = {};
};

}  // namespace dodge::qp
