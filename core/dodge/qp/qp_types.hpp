#pragma once
// The data, settings, results and status of the dense QP solver, in the shape of OSQP's API:
//   minimise ½ xᵀHx + gᵀx   subject to   lb ≤ x ≤ ub,   l ≤ Cx ≤ u.
// Capacities are template parameters so the MPC's instance is small and a test's can be large.
#include <Eigen/Core>

#include "dodge/qp/inline_matrix.hpp"

namespace dodge::qp {

// The problem. Only the leading n (variables) and m (rows of C) entries are read.
template <int NMax, int MMax>
struct QpData {
  static_assert(NMax > 0 && MMax > 0, "QP capacities must be positive");
  int n = 0, m = 0;                     // 1 <= n <= NMax, 0 <= m <= MMax
  // H and C are Eigen expressions (InlineMatrix: inline storage, no 128 KB Eigen limit).
  InlineMatrix<NMax, NMax> H;           // symmetric positive definite (top-left n x n)
  Eigen::Matrix<double, NMax, 1> g = Eigen::Matrix<double, NMax, 1>::Zero();
  Eigen::Matrix<double, NMax, 1> lb = Eigen::Matrix<double, NMax, 1>::Zero();  // -inf allowed
  Eigen::Matrix<double, NMax, 1> ub = Eigen::Matrix<double, NMax, 1>::Zero();  // +inf; lb == ub fixes x_i
  InlineMatrix<MMax, NMax> C;           // top-left m x n
  Eigen::Matrix<double, MMax, 1> l = Eigen::Matrix<double, MMax, 1>::Zero();  // l == u: equality
  Eigen::Matrix<double, MMax, 1> u = Eigen::Matrix<double, MMax, 1>::Zero();  // -inf / +inf allowed
};

// Which side of a bound or row is held with equality.
enum class ActiveState : signed char { Inactive = 0, AtLower = -1, AtUpper = 1 };

template <int NMax, int MMax>
struct QpActiveSet {
  ActiveState bounds[NMax];  // per variable
  ActiveState rows[MMax];    // per row of C
  QpActiveSet() { clear(); }
  // All inactive: a warm start from a cleared set is a cold start.
  void clear() {
    for (auto& b : bounds) b = ActiveState::Inactive;
    for (auto& r : rows) r = ActiveState::Inactive;
  }
};

struct QpSettings {
  // Cap on active-set changes (each constraint added or dropped counts one). The solver stops
  // there with status MaxIterations. The default is generous for large test problems; a real-time
  // caller sets its own (the MPC's QPs need ~20-60).
  int max_iterations = 10000;
  // A constraint counts as satisfied when its violation is at most
  // primal_tolerance * max(1, |bound|).
  double primal_tolerance = 1e-9;
  // Multipliers of the wrong sign smaller than dual_tolerance * max(1, max |multiplier|) are
  // rounding noise and are treated as zero (warm start, final refinement); larger ones in a warm
  // start drop the constraint.
  double dual_tolerance = 1e-9;
  // A constraint is linearly dependent on the active ones when the part of its normal outside
  // their span (in the H⁻¹ metric) is below this fraction of the whole.
  double dependence_tolerance = 1e-10;
  // Steps of iterative refinement of the final KKT system on the final active set (0 = none).
  int refinement_steps = 2;
};

enum class QpStatus : unsigned char {
  Solved,            // KKT conditions hold to the tolerances
  MaxIterations,     // stopped at max_iterations: x is the last (dual-feasible) iterate, and
                     // may violate constraints (primal_residual says by how much)
  PrimalInfeasible,  // the constraints admit no point (a dual step was unbounded)
  InvalidInput,      // the data failed validation; the solution is unchanged
  NumericalFailure,  // H is not numerically positive definite, or the factorisation broke down
};

// A short stable name: "solved", "max_iterations", "primal_infeasible", ...
const char* to_string(QpStatus status);

struct QpInfo {
  QpStatus status = QpStatus::InvalidInput;
  int iterations = 0;           // active-set changes in the main loop (adds + drops)
  int adds = 0, drops = 0;      // the two parts of iterations
  int zero_steps = 0;           // degenerate steps of length zero (a blocking multiplier was 0)
  int warm_start_kept = 0;      // warm-start constraints that entered the initial active set
  int warm_start_dropped = 0;   // ... that were rejected (dependent, wrong sign or infinite side)
  int active_bounds = 0, active_rows = 0;  // size of the final active set
  double objective = 0.0;       // ½ xᵀHx + gᵀx
  double primal_residual = 0.0; // max violation of lb ≤ x ≤ ub and l ≤ Cx ≤ u
  double dual_residual = 0.0;   // ‖Hx + g + y_bounds + Cᵀy_rows‖∞
};

// Sign convention: H x + g + y_bounds + Cᵀ y_rows = 0, y > 0 at an upper bound, y < 0 at a lower
// bound, y = 0 for inactive constraints.
template <int NMax, int MMax>
struct QpSolution {
  Eigen::Matrix<double, NMax, 1> x = Eigen::Matrix<double, NMax, 1>::Zero();
  Eigen::Matrix<double, NMax, 1> y_bounds = Eigen::Matrix<double, NMax, 1>::Zero();
  Eigen::Matrix<double, MMax, 1> y_rows = Eigen::Matrix<double, MMax, 1>::Zero();
  QpActiveSet<NMax, MMax> active;  // pass back as the next warm start
};

}  // namespace dodge::qp
