#pragma once
// QpSolver's main loop (qp_solver.hpp): Goldfarb–Idnani's iteration. Pick the most violated
// constraint; step in the dual (and the primal while the normal is independent of the active
// set) until a multiplier reaches zero (drop it) or the constraint holds (add it). Also the
// per-solve constraint data it reads: row norms, tolerances, each column's nonzero rows.
#include <cmath>

#include "dodge/qp/qp_solver.hpp"

namespace dodge::qp {

template <int NMax, int MMax>
bool QpSolver<NMax, MMax>::prepare_constraints() {
  for (int i = 0; i < m_; ++i) row_norm_(i) = 0.0;
  for (int j = 0; j < n_; ++j) {
    const double* c = &data_->C(0, j);
    int b = 0, e = m_;
    while (b < e && c[b] == 0.0) ++b;
    while (e > b && c[e - 1] == 0.0) --e;
    col_begin_[j] = b;
    col_end_[j] = e;
    double* sq = row_norm_.data();
    for (int i = b; i < e; ++i) sq[i] += c[i] * c[i];
  }
  if (m_ > 0 && !std::isfinite(row_norm_.head(m_).sum()) &&
      !all_finite(data_->C.topLeftCorner(m_, n_)))
    return false;
  for (int i = 0; i < m_; ++i) row_norm_(i) = std::sqrt(row_norm_(i));
  for (int k = 0; k < n_ + m_; ++k) {
    tol_lower_[k] = tolerance(lower(k));
    tol_upper_[k] = tolerance(upper(k));
    const double nk = norm(k);
    inverse_norm_[k] = 1.0 / (nk > kMinRowNorm ? nk : kMinRowNorm);
  }
  return true;
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::compute_row_values() {
  if (m_ == 0) return;
  double* cx = cx_.data();
  for (int i = 0; i < m_; ++i) cx[i] = 0.0;
  const double* x = x_.data();
  int j = 0;
  for (; j + 4 <= n_; j += 4) {
    if (x[j] == 0.0 && x[j + 1] == 0.0 && x[j + 2] == 0.0 && x[j + 3] == 0.0) continue;
    int b = col_begin_[j], e = col_end_[j];
    for (int t = 1; t < 4; ++t) {
      b = col_begin_[j + t] < b ? col_begin_[j + t] : b;
      e = col_end_[j + t] > e ? col_end_[j + t] : e;
    }
    if (b < e) kernels::add_matvec(cx + b, &data_->C(b, j), MMax, e - b, x + j, 4);
  }
  for (; j < n_; ++j)
    if (x[j] != 0.0 && col_begin_[j] < col_end_[j])
      kernels::add_matvec(cx + col_begin_[j], &data_->C(col_begin_[j], j), MMax,
                          col_end_[j] - col_begin_[j], x + j, 1);
}

template <int NMax, int MMax>
bool QpSolver<NMax, MMax>::most_violated(int& k_out, int& side_out) const {
  double best = 0.0;
  k_out = -1;
  auto consider = [&](int k, double v, double lo, double hi) {
    if (position_[k] >= 0) return;
    if (lo > -INFINITY && lo - v > tol_lower_[k] && (lo - v) * inverse_norm_[k] > best) {
      best = (lo - v) * inverse_norm_[k];
      k_out = k;
      side_out = 1;
    }
    if (hi < INFINITY && v - hi > tol_upper_[k] && (v - hi) * inverse_norm_[k] > best) {
      best = (v - hi) * inverse_norm_[k];
      k_out = k;
      side_out = -1;
    }
  };
  const Data& d = *data_;
  for (int k = 0; k < n_; ++k) consider(k, x_(k), d.lb(k), d.ub(k));
  for (int i = 0; i < m_; ++i) consider(n_ + i, cx_(i), d.l(i), d.u(i));
  return k_out >= 0;
}

template <int NMax, int MMax>
QpStatus QpSolver<NMax, MMax>::main_loop() {
  const int max_it = settings_.max_iterations;
  for (;;) {
    compute_row_values();
    int p = -1, side = 1;
    if (!most_violated(p, side)) return QpStatus::Solved;
    if (info_.iterations >= max_it) return QpStatus::MaxIterations;
    double u_p = 0.0;
    project(p, side, d_);
    // Steps towards satisfying p: partial steps drop a blocking constraint, a full step adds p.
    for (;;) {
      const double tail = factor_.tail_norm(d_);
      const bool dependent = !(tail > settings_.dependence_tolerance * d_.head(n_).norm());
      factor_.dual_direction(d_, r_);
      const int q = factor_.q();
      // Dual step: the first inequality multiplier to reach zero.
      double t1 = INFINITY;
      int block = -1;
      const double r_floor = kBlockingFloor * (q > 0 ? r_.head(q).cwiseAbs().maxCoeff() : 0.0);
      for (int i = 0; i < q; ++i) {
        if (equality_[i] || !(r_(i) > r_floor)) continue;
        const double t = (u_(i) > 0.0 ? u_(i) : 0.0) / r_(i);
        if (t < t1 || (t == t1 && block >= 0 && active_[i] < active_[block])) {
          t1 = t;
          block = i;
        }
      }
      // Primal step: to p's boundary along z (zᵀn_p = ‖d₂‖²).
      const double s_p = side * (value_now(p) - limit(p, side));
      const double t2 = dependent ? INFINITY : -s_p / (tail * tail);
      if (t1 == INFINITY && t2 == INFINITY) return QpStatus::PrimalInfeasible;
      const double t = std::fmin(t1, t2);
      if (t == 0.0) ++info_.zero_steps;
      u_.head(q) -= t * r_.head(q);
      u_p += t;
      if (!dependent) {
        factor_.primal_direction(d_, z_);
        x_.head(n_) += t * z_.head(n_);
      }
      ++info_.iterations;
      if (t2 <= t1) {
        push_active(p, side, d_, u_p, &z_);  // t2 finite: z_ is J₂d₂
        ++info_.adds;
        break;
      }
      drop_active(block, &d_);  // keeps d_ = Jᵀn_p
      ++info_.drops;
      if (info_.iterations >= max_it) {
        pending_ = p;
        pending_side_ = side;
        pending_u_ = u_p;
        return QpStatus::MaxIterations;
      }
    }
  }
}

}  // namespace dodge::qp
