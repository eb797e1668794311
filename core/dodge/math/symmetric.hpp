#pragma once
// Checks on matrices that cross into the core: finiteness, symmetry and positive definiteness.
// Fixed-size only, so no check ever allocates.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

namespace dodge {

template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m(i, j))) return false;
  return true;
}

// |m - m^T| <= rel_tol * max(1, max|m|) element-wise. False for non-square or non-finite input.
template <typename Derived>
bool is_symmetric(const Eigen::MatrixBase<Derived>& m, double rel_tol = 1e-9) {
  if (m.rows() != m.cols() || !all_finite(m)) return false;
  double scale = 1.0;
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) scale = std::fmax(scale, std::fabs(m(i, j)));
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = j + 1; i < m.rows(); ++i)
      if (std::fabs(m(i, j) - m(j, i)) > rel_tol * scale) return false;
  return true;
}

// Symmetric and positive definite (a Cholesky factorisation exists). Fixed-size types only.
template <typename Scalar, int N>
bool is_positive_definite(const Eigen::Matrix<Scalar, N, N>& m, double rel_tol = 1e-9) {
  static_assert(N != Eigen::Dynamic, "fixed-size matrices only (no allocation in core)");
  if (!is_symmetric(m, rel_tol)) return false;
  const Eigen::LLT<Eigen::Matrix<Scalar, N, N>> llt(m);
  if (llt.info() != Eigen::Success) return false;
  // LLT accepts tiny pivots; require each to be a meaningful fraction of the diagonal.
  const auto& l = llt.matrixLLT();
  for (int i = 0; i < N; ++i)
    if (!(l(i, i) > 0.0) || l(i, i) * l(i, i) < 1e-14 * std::fabs(m(i, i))) return false;
  return true;
}

// A covariance the core accepts: finite, symmetric and positive definite.
template <typename Scalar, int N>
bool is_covariance(const Eigen::Matrix<Scalar, N, N>& m) {
  return is_positive_definite(m);
}

}  // namespace dodge
