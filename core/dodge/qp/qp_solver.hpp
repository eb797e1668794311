#pragma once
// Dense QP solver: Goldfarb–Idnani's dual active-set method.
//
// Why this method: the MPC's condensed QPs are small and dense (n ≈ 100, a few hundred rows) with
// a positive definite H, which is exactly the dual method's home ground. It starts from the
// unconstrained minimiser (no phase 1), every iterate is dual feasible, each full step strictly
// increases the dual objective so no active set repeats (finite termination, no cycling even on
// degenerate problems: zero-length steps only happen while dropping, and at most q in a row),
// and infeasibility shows as an unbounded dual step. The factorisation J = L⁻ᵀQ (gi_factor.hpp)
// is updated on add (a Householder reflection) and drop (Givens rotations), as in quadprog and
// eiquadprog.
//
// Bounds are handled as bounds: their normal is a unit vector, so the projection Jᵀe_i is a row
// of J (O(n), not O(n²)) and their slacks are read off x directly.
//
// Warm start: fixed variables and the warm start's bounds enter with the Cholesky factorisation
// itself (ordered last, their rows of J = L⁻ᵀ are already triangular: gi_factor.hpp), then the
// equality rows and the warm start's rows while linearly independent; x and the multipliers
// then solve the equality-constrained QP on that set,
// and inequalities whose multipliers have the wrong sign are dropped (most negative first) until
// the pair is dual feasible — the state the main loop needs.
//
// Determinism: ties (most violated constraint, blocking constraint) go to the lowest constraint
// index (bounds 0..n-1, then rows n..n+m-1). No clocks, no randomness, no allocation.
#include <cmath>

#include "dodge/qp/dense_kernels.hpp"
#include "dodge/qp/gi_factor.hpp"
#include "dodge/qp/qp_types.hpp"
#include "dodge/qp/qp_validate.hpp"

namespace dodge::qp {

template <int NMax, int MMax>
class QpSolver {
 public:
  using Data = QpData<NMax, MMax>;
  using ActiveSet = QpActiveSet<NMax, MMax>;
  using Solution = QpSolution<NMax, MMax>;

  explicit QpSolver(const QpSettings& settings = QpSettings{}) : settings_(settings) {}

  // Solves data; warm_start = nullptr (or a cleared set) is a cold start. Returns info().status.
  // InvalidInput leaves solution() as it was.
  QpStatus solve(const Data& data, const ActiveSet* warm_start = nullptr);

  // Optional, ahead of solve() (an MPC's preparation phase, before g, l, u and the rows of C are
  // final): the Cholesky factorisation of H with the initial bounds that data's lb, ub and
  // warm_start give, kept for the next solve(). That solve reuses it when H and those bounds are
  // bitwise the same (checked), else it factorises again: the result is identical either way.
  // False (nothing kept) when H or the sizes are invalid or H is not positive definite.
  bool prefactorise(const Data& data, const ActiveSet* warm_start = nullptr);

  const Solution& solution() const { return solution_; }
  const QpInfo& info() const { return info_; }
  QpSettings& settings() { return settings_; }
  const QpSettings& settings() const { return settings_; }

 private:
  using VecN = Eigen::Matrix<double, NMax, 1>;
  using VecM = Eigen::Matrix<double, MMax, 1>;
  static constexpr int kConstraints = NMax + MMax;
  // KKT residuals below this fraction of the problem's scale are rounding: no refinement.
  static constexpr double kRoundingLevel = 1e-14;

  // --- constraints: k < n is the bound on x_k, k >= n is row k - n of C. side +1 is the lower
  // limit (aᵀx >= lo), -1 the upper (-aᵀx >= -hi); the GI normal is side · a.
  double lower(int k) const { return k < n_ ? data_->lb(k) : data_->l(k - n_); }
  double upper(int k) const { return k < n_ ? data_->ub(k) : data_->u(k - n_); }
  double limit(int k, int side) const { return side > 0 ? lower(k) : upper(k); }
  bool is_equality(int k) const { return lower(k) == upper(k); }
  double norm(int k) const { return k < n_ ? 1.0 : row_norm_(k - n_); }
  // aᵀv for constraint k.
  double dot(int k, const VecN& v) const {
    return k < n_ ? v(k) : data_->C.row(k - n_).head(n_).dot(v.head(n_).transpose());
  }
  // d = Jᵀ (side · a_k)
  void project(int k, int side, VecN& d);
  // Adds k with projected normal d to the factorisation and the active list.
  void push_active(int k, int side, VecN& d, double multiplier, const VecN* z = nullptr);
  void drop_active(int l, VecN* d = nullptr);
  bool independent(const VecN& d) const {
    return factor_.tail_norm(d) > settings_.dependence_tolerance * d.head(n_).norm();
  }

  bool matches_prefactorised(const Data& data, int bounds) const;

  // --- initial working set: fixed variables and the warm start's bounds (inside the
  // factorisation), then equality rows and the warm start's rows; then the equality-constrained
  // solution and a dual-feasible set.
  // Lists the initial bounds in active_/side_/equality_/bound_sign_ and returns their number.
  int initial_bounds(const ActiveSet* warm);
  void start_working_set(const ActiveSet* warm);
  bool try_add_initial(int k, int side, bool from_warm_start);
  // x and u of min ½xᵀHx + gᵀx s.t. the active constraints hold with equality:
  //   w = b - Nᵀx₀, t = R⁻ᵀw, x = x₀ + J₁t, u = R⁻¹t.
  void solve_on_working_set();
  double max_abs_multiplier() const {
    const int q = factor_.q();
    return q > 0 ? u_.head(q).cwiseAbs().maxCoeff() : 0.0;
  }

  // --- per-solve constraint data: each column's nonzero row range (the MPC's condensed C is
  // block lower triangular: about half of it is zero), the rows' norms, and each side's
  // tolerance and scale for most_violated(). False when C has a NaN or an infinity (a squared
  // norm that is not finite, confirmed entry by entry: huge finite entries overflow it too).
  bool prepare_constraints();

  // --- the main loop of Goldfarb–Idnani.
  // cx = C x, column by column over each column's nonzero rows, four columns at a time.
  void compute_row_values();
  double value(int k) const { return k < n_ ? x_(k) : cx_(k - n_); }
  double tolerance(double bound) const {
    const double a = std::abs(bound);
    return settings_.primal_tolerance * (a > 1.0 ? a : 1.0);
  }
  // The most violated inactive constraint (violation scaled by its normal's norm), lowest index
  // on ties; false when all hold to tolerance.
  bool most_violated(int& k_out, int& side_out) const;

  QpStatus main_loop();
  // aᵀx at the current x (rows recomputed: x moved since compute_row_values()).
  double value_now(int k) const { return dot(k, x_); }

  // --- final refinement: Newton steps on the KKT system of the final active set,
  //   δx = -J₂J₂ᵀr_d - J₁R⁻ᵀr_p,  δu = R⁻¹(J₁ᵀr_d - R⁻ᵀr_p),
  // with r_d = Hx + g - Nu and r_p = Nᵀx - b; a step is kept only when it reduces the residuals,
  // and none is taken when they are already at rounding level.
  void refine();
  // Writes the multipliers into y and r_d = Hx + g + y_b + Cᵀy_r into rd_ (Cᵀy_r over the active
  // rows only: the others have y = 0), sets kkt_scale_, and returns the larger of ‖r_d‖∞ and the
  // active constraints' largest |residual|.
  double kkt_error();
  // y = -side · u for the active constraints (and the pending one at an iteration cap).
  void write_multipliers();
  void set_multiplier(int k, double y) {
    if (k < n_) solution_.y_bounds(k) = y;
    else solution_.y_rows(k - n_) = y;
  }

  void finish(QpStatus status);

  QpSettings settings_;
  Solution solution_;
  QpInfo info_;
  GiFactor<NMax> factor_;
  const Data* data_ = nullptr;
  int n_ = 0, m_ = 0;
  // Active list in factorisation order: constraint index, side, equality flag, multiplier.
  int active_[NMax] = {};
  signed char side_[NMax] = {};
  bool equality_[NMax] = {};
  double bound_sign_[NMax] = {};  // side_ of the initial bounds, for the factorisation
  // What prefactorise() factorised: H and the initial bounds.
  bool prefactorised_ = false;
  int prefactorised_n_ = 0, prefactorised_bounds_ = 0;
  InlineMatrix<NMax, NMax> prefactorised_h_;
  int prefactorised_var_[NMax] = {};
  double prefactorised_sign_[NMax] = {};
  VecN u_ = VecN::Zero();
  int position_[kConstraints] = {};  // position in the active list, -1 when inactive
  int pending_ = -1, pending_side_ = 1;
  double pending_u_ = 0.0;
  VecN x_ = VecN::Zero(), x_unconstrained_ = VecN::Zero(), x_backup_ = VecN::Zero();
  VecN u_backup_ = VecN::Zero();
  VecN d_ = VecN::Zero(), z_ = VecN::Zero(), r_ = VecN::Zero(), normal_ = VecN::Zero();
  VecN work_ = VecN::Zero(), rd_ = VecN::Zero();
  double kkt_scale_ = 1.0;
  VecM cx_ = VecM::Zero(), row_norm_ = VecM::Zero();
  int col_begin_[NMax] = {}, col_end_[NMax] = {};  // nonzero rows of C's columns
  double tol_lower_[kConstraints] = {}, tol_upper_[kConstraints] = {};
  double inverse_norm_[kConstraints] = {};
};

// --- member definitions (out of the class so that extern template declarations keep them
// from being compiled again in every file that uses an explicitly instantiated size).

template <int NMax, int MMax>
QpStatus QpSolver<NMax, MMax>::solve(const Data& data, const ActiveSet* warm_start) {
  if (!valid_qp_data_except_c(data) ||
      (warm_start && !valid_active_set(*warm_start, data.n, data.m)) ||
      settings_.max_iterations < 0) {
    info_ = QpInfo{};
    info_.status = QpStatus::InvalidInput;
    return info_.status;
  }
  data_ = &data;
  n_ = data.n;
  m_ = data.m;
  if (!prepare_constraints()) {  // C not finite
    info_ = QpInfo{};
    info_.status = QpStatus::InvalidInput;
    return info_.status;
  }
  info_ = QpInfo{};
  pending_ = -1;
  for (int k = 0; k < n_ + m_; ++k) position_[k] = -1;
  // Fixed variables and the warm start's bounds enter with the factorisation itself (or with
  // the one prefactorise() made of the same H and bounds).
  const int bounds = initial_bounds(warm_start);
  const bool reuse = prefactorised_ && matches_prefactorised(data, bounds);
  prefactorised_ = false;  // this solve's adds and drops change the factorisation
  if (!reuse && !factor_.factorise(data.H, n_, active_, bound_sign_, bounds)) {
    solution_.x.head(n_).setZero();
    solution_.y_bounds.head(n_).setZero();
    if (m_ > 0) solution_.y_rows.head(m_).setZero();
    solution_.active.clear();
    info_.status = QpStatus::NumericalFailure;
    info_.primal_residual = info_.dual_residual = INFINITY;
    return info_.status;
  }
  factor_.unconstrained_minimiser(data.g, x_unconstrained_);

  start_working_set(warm_start);
  QpStatus status = main_loop();
  if (status == QpStatus::Solved) refine();
  finish(status);
  return status;
}

template <int NMax, int MMax>
bool QpSolver<NMax, MMax>::prefactorise(const Data& data, const ActiveSet* warm_start) {
  prefactorised_ = false;
  if (!valid_qp_data_except_c(data) ||
      (warm_start && !valid_active_set(*warm_start, data.n, data.m)))
    return false;
  data_ = &data;
  n_ = data.n;
  m_ = data.m;
  for (int k = 0; k < n_ + m_; ++k) position_[k] = -1;
  const QpInfo info = info_;  // initial_bounds() counts into info_: info() stays the last solve's
  const int bounds = initial_bounds(warm_start);
  info_ = info;
  if (!factor_.factorise(data.H, n_, active_, bound_sign_, bounds)) return false;
  prefactorised_h_.topLeftCorner(n_, n_) = data.H.topLeftCorner(n_, n_);
  prefactorised_n_ = n_;
  prefactorised_bounds_ = bounds;
  for (int i = 0; i < bounds; ++i) {
    prefactorised_var_[i] = active_[i];
    prefactorised_sign_[i] = bound_sign_[i];
  }
  prefactorised_ = true;
  return true;
}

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
    inverse_norm_[k] = 1.0 / (nk > 1e-300 ? nk : 1e-300);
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
      const double r_floor = 1e-13 * (q > 0 ? r_.head(q).cwiseAbs().maxCoeff() : 0.0);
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
