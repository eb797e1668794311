#pragma once
// QpSolver's working set (qp_solver.hpp): adding and dropping a constraint with the
// factorisation's update (gi_factor.hpp), and the initial working set: fixed variables and the
// warm start's bounds inside the factorisation, then the equality rows and the warm start's rows
// while linearly independent, then the drops that make it dual feasible.
#include <cmath>

#include "dodge/qp/qp_solver.hpp"

namespace dodge::qp {

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::project(int k, int side, VecN& d) {
  if (k < n_) {
    factor_.project_unit(k, double(side), d);
  } else {
    normal_.head(n_) = double(side) * data_->C.row(k - n_).head(n_).transpose();
    factor_.project_dense(normal_, d);
  }
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::push_active(int k, int side, VecN& d, double multiplier, const VecN* z) {
  const int q = factor_.q();
  factor_.add(d, z);
  active_[q] = k;
  side_[q] = static_cast<signed char>(side);
  equality_[q] = is_equality(k);
  u_(q) = multiplier;
  position_[k] = q;
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::drop_active(int l, VecN* d) {
  const int q = factor_.q();
  position_[active_[l]] = -1;
  for (int i = l; i + 1 < q; ++i) {
    active_[i] = active_[i + 1];
    side_[i] = side_[i + 1];
    equality_[i] = equality_[i + 1];
    u_(i) = u_(i + 1);
    position_[active_[i]] = i;
  }
  factor_.drop(l, d);
}

template <int NMax, int MMax>
bool QpSolver<NMax, MMax>::matches_prefactorised(const Data& data, int bounds) const {
  if (prefactorised_n_ != n_ || prefactorised_bounds_ != bounds) return false;
  for (int i = 0; i < bounds; ++i)
    if (prefactorised_var_[i] != active_[i] || prefactorised_sign_[i] != bound_sign_[i])
      return false;
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i)
      if (!(prefactorised_h_(i, j) == data.H(i, j))) return false;
  return true;
}

template <int NMax, int MMax>
int QpSolver<NMax, MMax>::initial_bounds(const ActiveSet* warm) {
  int count = 0;
  auto list = [&](int k, int side, bool equality) {
    active_[count] = k;
    side_[count] = static_cast<signed char>(side);
    equality_[count] = equality;
    bound_sign_[count] = double(side);
    u_(count) = 0.0;
    position_[k] = count;
    ++count;
  };
  for (int k = 0; k < n_; ++k)
    if (is_equality(k)) list(k, 1, true);
  if (warm) {
    for (int k = 0; k < n_; ++k) {
      const ActiveState s = warm->bounds[k];
      if (s == ActiveState::Inactive || is_equality(k)) continue;
      const int side = s == ActiveState::AtLower ? 1 : -1;
      if (!std::isfinite(limit(k, side))) {
        ++info_.warm_start_dropped;
        continue;
      }
      list(k, side, false);
      ++info_.warm_start_kept;
    }
  }
  return count;
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::start_working_set(const ActiveSet* warm) {
  for (int k = n_; k < n_ + m_; ++k)
    if (is_equality(k)) try_add_initial(k, 1, false);
  if (warm) {
    for (int k = n_; k < n_ + m_; ++k) {
      const ActiveState s = warm->rows[k - n_];
      if (s == ActiveState::Inactive || is_equality(k)) continue;
      const int side = s == ActiveState::AtLower ? 1 : -1;
      if (!std::isfinite(limit(k, side))) {
        ++info_.warm_start_dropped;
        continue;
      }
      if (try_add_initial(k, side, true)) ++info_.warm_start_kept;
    }
  }
  for (;;) {
    solve_on_working_set();
    // Inequalities with a wrong-sign multiplier leave, the most negative first.
    const double floor = -settings_.dual_tolerance * (1.0 + max_abs_multiplier());
    int worst = -1;
    for (int i = 0; i < factor_.q(); ++i)
      if (!equality_[i] && u_(i) < floor && (worst < 0 || u_(i) < u_(worst) ||
                                              (u_(i) == u_(worst) && active_[i] < active_[worst])))
        worst = i;
    if (worst < 0) break;
    drop_active(worst);
    ++info_.warm_start_dropped;
    --info_.warm_start_kept;
  }
  for (int i = 0; i < factor_.q(); ++i)
    if (!equality_[i] && u_(i) < 0.0) u_(i) = 0.0;
}

template <int NMax, int MMax>
bool QpSolver<NMax, MMax>::try_add_initial(int k, int side, bool from_warm_start) {
  project(k, side, d_);
  if (!independent(d_)) {
    if (from_warm_start) ++info_.warm_start_dropped;
    return false;  // a dependent equality is checked (and may be infeasible) in the main loop
  }
  push_active(k, side, d_, 0.0);
  return true;
}

template <int NMax, int MMax>
void QpSolver<NMax, MMax>::solve_on_working_set() {
  const int q = factor_.q();
  x_.head(n_) = x_unconstrained_.head(n_);
  if (q == 0) return;
  for (int i = 0; i < q; ++i)
    work_(i) = side_[i] * (limit(active_[i], side_[i]) - dot(active_[i], x_unconstrained_));
  const auto R = factor_.R().topLeftCorner(q, q);
  R.transpose().template triangularView<Eigen::Lower>().solveInPlace(work_.head(q));
  x_.head(n_).noalias() += factor_.J().topLeftCorner(n_, q) * work_.head(q);
  u_.head(q) = work_.head(q);
  R.template triangularView<Eigen::Upper>().solveInPlace(u_.head(q));
}

}  // namespace dodge::qp
