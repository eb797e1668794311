#pragma once
// Parameters of the obstacle tracker and predictor (paper §III-B, §IV-B; docs/design.md
// "Tracker"), declared in tracker_params.def (name, default, unit, range, purpose;
// docs/parameters.md lists them). Defaults suit walking people seen by a D435 at 60 Hz.
#include "dodge/capacity.hpp"
#include "dodge/param/table.hpp"
#include "dodge/status.hpp"

namespace dodge {

// How predict() propagates the position covariance over the MPC horizon.
enum class PredictionCovariance : unsigned char {
  // Eq. 8 with erratum 2: Σ_o^{k+1} = Σ_o^k + Σ_{o,v} Δt², Σ_{o,v} constant and bounded (§IV-B).
  // Grows linearly in k. The paper's planner is tuned to this; it is the default.
  PaperEq8 = 0,
  // Exact Kalman propagation of the position block under constant velocity and white
  // acceleration: Σ_p(t) = Σ_p + t(Σ_pv + Σ_vp) + t² Σ_v + Q_pp(t), with Σ_v bounded the same way.
  // Grows with t² to t³: honest but conservative.
  ExactKalman,
};

inline constexpr param::EnumName<PredictionCovariance> kPredictionCovarianceNames[] = {
    {"paper_eq8", PredictionCovariance::PaperEq8},
    {"exact_kalman", PredictionCovariance::ExactKalman},
};

// The M-of-N confirmation keeps its last N hits in a 32-bit mask.
inline constexpr int kMaxConfirmWindow = 32;

struct TrackerParams {
#include "dodge/param/fields.inc"
#include "dodge/track/tracker_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, TrackerParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/track/tracker_params.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range, confirm_hits <= confirm_window,
// fov_min_range_m < fov_max_range_m and the off thresholds below the on ones; else InvalidInput.
Status validate(const TrackerParams& params);

}  // namespace dodge
