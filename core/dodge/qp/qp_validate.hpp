#pragma once
// Validation of a QP before the solver touches its workspace (InvalidInput, no side effect).
#include <cmath>

#include "dodge/qp/qp_types.hpp"

namespace dodge::qp {

// A lower and upper limit pair is valid when neither is NaN, lo <= hi, lo < +inf and hi > -inf.
inline bool valid_limits(double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi)) return false;
  if (lo > hi) return false;
  return lo < INFINITY && hi > -INFINITY;
}

// One vectorisable pass: x · 0 is 0 for finite x and NaN for ±inf and NaN.
template <typename Derived>
bool all_finite(const Eigen::MatrixBase<Derived>& m) {
  return (m.array() * 0.0).sum() == 0.0;
}

// valid_qp_data without C's finiteness (the solver checks C through its row norms, which it
// computes anyway: one pass over C instead of two).
template <int NMax, int MMax>
bool valid_qp_data_except_c(const QpData<NMax, MMax>& d) {
  if (d.n < 1 || d.n > NMax || d.m < 0 || d.m > MMax) return false;
  const int n = d.n, m = d.m;
  if (!all_finite(d.H.topLeftCorner(n, n)) || !all_finite(d.g.head(n))) return false;
  const auto H = d.H.topLeftCorner(n, n);
  const double limit = 1e-9 * H.cwiseAbs().maxCoeff();
  for (int j = 1; j < n; ++j)  // column j against row j, both as vectors
    if ((H.col(j).head(j) - H.row(j).head(j).transpose()).cwiseAbs().maxCoeff() > limit) return false;
  for (int i = 0; i < n; ++i)
    if (!valid_limits(d.lb(i), d.ub(i))) return false;
  for (int i = 0; i < m; ++i)
    if (!valid_limits(d.l(i), d.u(i))) return false;
  return true;
}

// Sizes within capacity; H, g and C finite; H symmetric to 1e-9 of its largest entry; limits
// valid. Positive definiteness is checked by the factorisation (NumericalFailure).
template <int NMax, int MMax>
bool valid_qp_data(const QpData<NMax, MMax>& d) {
  if (!valid_qp_data_except_c(d)) return false;
  return d.m == 0 || all_finite(d.C.topLeftCorner(d.m, d.n));
}

template <int NMax, int MMax>
bool valid_active_set(const QpActiveSet<NMax, MMax>& a, int n, int m) {
  auto ok = [](ActiveState s) {
    return s == ActiveState::Inactive || s == ActiveState::AtLower || s == ActiveState::AtUpper;
  };
  for (int i = 0; i < n; ++i)
    if (!ok(a.bounds[i])) return false;
  for (int i = 0; i < m; ++i)
    if (!ok(a.rows[i])) return false;
  return true;
}

}  // namespace dodge::qp
