#pragma once
// Prediction of one track over the MPC horizon (eqs. 8, 9 with erratum 2).
#include "dodge/prediction.hpp"
#include "dodge/track/track.hpp"
#include "dodge/track/tracker_params.hpp"

namespace dodge {

// §IV-B: the velocity covariance is bounded before prediction. Returns the congruence
// T = V diag(min(1, σ_max/√λ)) Vᵀ (Σ_v = V Λ Vᵀ) that maps Σ_v to a covariance whose
// eigenvalues are at most σ_max²; applied to the v rows of the joint covariance it keeps the
// joint covariance positive semi-definite.
Mat3 velocity_bound_transform(const Mat3& sigma_v, double max_sigma_v);

// For a coasting track, adds to P (the track's covariance propagated to t0_s) the horizontal
// white acceleration of density coast_sigma_accel_xy_mps2 beyond the model's sigma_accel_xy,
// over the time since its last match (tracker_params.hpp): what the planner is told about a
// person out of view. Only the prediction handed to the planner: the filter keeps its own Q,
// and with it its association gate (a coasting gate grown to metres let clutter re-acquire it).
void add_unseen_acceleration(const Track& track, double t0_s, const TrackerParams& params,
                             double sigma_accel_xy, TrackCovariance& P);

// Fills `out` for stages k = 0..num_stages at t0_s + k dt_s:
//  - stage 0: the filter state propagated exactly (F, Q) from the track's time to t0_s
//    (backwards: mean only, covariance held);
//  - stages k ≥ 1: p^{k+1} = p^k + v Δt, and per params.prediction_covariance either eq. 8 with
//    erratum 2, Σ^{k+1} = Σ^k + Σ_v Δt² (Σ_v bounded), or the exact Kalman position block;
//  - semi-axes (√3/2)(l, w, h) (eq. 9), each side at least min_size_m;
//  - yaw: the camera-facing yaw of the last matched box. Its l axis is the thickness the
//    detector measured along the line of sight and w the width across it, so this is the
//    frame in which (l, w) were measured; a walking direction would pair them with the wrong
//    axes, and is undefined for a standing person.
// InvalidInput when num_stages ∉ [1, kMaxHorizon], dt_s ≤ 0 or t0_s is not finite.
Status predict_obstacle(const Track& track, double t0_s, int num_stages, double dt_s,
                        const TrackerParams& params, PredictedObstacle& out);

}  // namespace dodge
