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
  // Dual-direction entries below this fraction of the largest are rounding: they block no step.
  static constexpr double kBlockingFloor = 1e-13;
  // A row whose normal is (numerically) zero has its violation scaled as if its norm were this.
  static constexpr double kMinRowNorm = 1e-300;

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

}  // namespace dodge::qp

// The member definitions, by phase of the solve.
#include "dodge/qp/qp_solver_main_loop.hpp"
#include "dodge/qp/qp_solver_refinement.hpp"
#include "dodge/qp/qp_solver_working_set.hpp"
