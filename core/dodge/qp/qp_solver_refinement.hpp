#pragma once
// QpSolver's end of a solve (qp_solver.hpp): Newton refinement on the KKT system of the final
// active set, the multipliers, and the solution and its residuals written out.
#include <cmath>

#include "dodge/qp/qp_solver.hpp"

namespace dodge::qp {

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::refine() {
  const int q = factor_.q();
  double error = kkt_error();
  for (int step = 0; step < settings_.refinement_steps; ++step) {
    if (!(error > kRoundingLevel * kkt_scale_)) return;
    x_backup_.head(n_) = x_.head(n_);
    u_backup_.head(q) = u_.head(q);
    for (int i = 0; i < q; ++i) work_(i) = side_[i] * (value_now(active_[i]) - limit(active_[i], side_[i]));
    const auto R = factor_.R().topLeftCorner(q, q);
    const auto J = factor_.J().topLeftCorner(n_, n_);
    R.transpose().template triangularView<Eigen::Lower>().solveInPlace(work_.head(q));
    d_.head(n_).noalias() = J.transpose() * rd_.head(n_);  // Jᵀr_d
    x_.head(n_).noalias() -= J.rightCols(n_ - q) * d_.segment(q, n_ - q);
    x_.head(n_).noalias() -= J.leftCols(q) * work_.head(q);
    r_.head(q) = d_.head(q) - work_.head(q);
    R.template triangularView<Eigen::Upper>().solveInPlace(r_.head(q));
    u_.head(q) += r_.head(q);
    const double floor = -settings_.dual_tolerance * (1.0 + max_abs_multiplier());
    bool signs_ok = true;
    for (int i = 0; i < q; ++i) {
      if (equality_[i]) continue;
      if (u_(i) < floor) signs_ok = false;
      if (u_(i) < 0.0) u_(i) = 0.0;
    }
    const double after = signs_ok ? kkt_error() : INFINITY;
    if (!(after < error)) {
      x_.head(n_) = x_backup_.head(n_);
      u_.head(q) = u_backup_.head(q);
      kkt_error();
      return;
    }
    error = after;
  }
}

template <int NMax, int MMax>
double QpSolver<NMax, MMax>::kkt_error() {
  write_multipliers();
  const Data& d = *data_;
  rd_.head(n_).noalias() = d.H.topLeftCorner(n_, n_) * x_.head(n_);
  kkt_scale_ = 1.0 + std::fmax(rd_.head(n_).cwiseAbs().maxCoeff(), d.g.head(n_).cwiseAbs().maxCoeff());
  rd_.head(n_) += d.g.head(n_) + solution_.y_bounds.head(n_);
  double e = 0.0;
  for (int i = 0; i < factor_.q(); ++i) {
    const int k = active_[i];
    if (k >= n_) rd_.head(n_) += solution_.y_rows(k - n_) * d.C.row(k - n_).head(n_).transpose();
    e = std::fmax(e, std::abs(value_now(k) - limit(k, side_[i])));
  }
  if (pending_ >= n_)
    rd_.head(n_) += solution_.y_rows(pending_ - n_) * d.C.row(pending_ - n_).head(n_).transpose();
  return std::fmax(e, rd_.head(n_).cwiseAbs().maxCoeff());
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::write_multipliers() {
  solution_.y_bounds.head(n_).setZero();
  if (m_ > 0) solution_.y_rows.head(m_).setZero();
  for (int i = 0; i < factor_.q(); ++i) set_multiplier(active_[i], -side_[i] * u_(i));
  if (pending_ >= 0) set_multiplier(pending_, -pending_side_ * pending_u_);
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::finish(QpStatus status) {
  info_.status = status;
  solution_.x.head(n_) = x_.head(n_);
  kkt_error();
  info_.dual_residual = rd_.head(n_).cwiseAbs().maxCoeff();
  solution_.active.clear();
  for (int i = 0; i < factor_.q(); ++i) {
    const int k = active_[i];
    ActiveState s = side_[i] > 0 ? ActiveState::AtLower : ActiveState::AtUpper;
    if (equality_[i]) s = (-side_[i] * u_(i)) > 0.0 ? ActiveState::AtUpper : ActiveState::AtLower;
    if (k < n_) {
      solution_.active.bounds[k] = s;
      ++info_.active_bounds;
    } else {
      solution_.active.rows[k - n_] = s;
      ++info_.active_rows;
    }
  }
  compute_row_values();
  double viol = 0.0;
  for (int k = 0; k < n_ + m_; ++k) {
    const double below = lower(k) - value(k), above = value(k) - upper(k);
    viol = below > viol ? below : viol;
    viol = above > viol ? above : viol;
  }
  info_.primal_residual = viol;
  const auto x = x_.head(n_);
  info_.objective =
      0.5 * x.dot(data_->H.topLeftCorner(n_, n_) * x) + data_->g.head(n_).dot(x);
}

}  // namespace dodge::qp
