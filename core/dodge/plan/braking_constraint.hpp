#pragma once
// Braking feasibility toward a dynamic obstacle: the MAV may close in on an obstacle's inflated
// ellipsoid only as fast as it can still null the closing speed before reaching it.
//
// Why: the chance constraint (eq. 12) keeps the plan out of the *predicted* ellipsoids, but a
// walker's prediction is worst exactly when it matters (a walker turning in view: the track lags
// the turn, then overshoots). A plan that passes a gap at full speed, relying on the prediction
// being right for the next second, cannot recover when it is wrong. This row bounds the
// approach speed by what one can brake from, so that a corrected prediction can still be met.
//
// With q = Omega^{1/2}(p - p_o) (erratum 3's space), g_w = Omega^{1/2} q/|q| (d|q|/dp) and
// e = g_w / |g_w| the unit direction away from the obstacle in W:
//   d = (|q| - 1) / |g_w|        first-order distance to the inflated surface (exact for a
//                                sphere: |p - p_o| - R)
//   c = -e^T (v - v_o)           closing speed, relative to the obstacle's velocity
//   h = d - m - gate (t_r c + max(c, 0)^2 / (2 a)) >= 0
// i.e. after a reaction time t_r at the current closing speed and braking at a, the relative
// motion stops at least m outside the inflated ellipsoid. (Relative braking: the MAV must
// reach the obstacle's own approach speed away from it, which it can at walking speeds.)
//
// A pure braking bound would also slow a head-on pass at a safe lateral offset, where the MAV
// escapes by flying past, not by stopping. So the braking term is gated by the relative motion:
// gate = 1 when the straight relative line passes the ellipsoid at a miss distance (q units)
// below 1, falling linearly to 0 at gate_miss_q, and 0 when receding (c <= 0).
//
// Linearised about the last plan (the SQP row): the direction e and the gate are held, as the
// chance row holds its square-root term, so dh/dp = e and dh/dv = gate (t_r + max(c,0)/a) e.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

struct BrakingConstraintValue {
  double h = 0.0;                // >= 0: braking-feasible
  double distance_m = 0.0;       // d
  double closing_mps = 0.0;      // c
  double gate = 0.0;             // in [0, 1]; 0: the row is off
  Vec3 gradient_p = Vec3::Zero();  // dh/dp (e, the direction and the gate held)
  Vec3 gradient_v = Vec3::Zero();  // dh/dv
};

// The braking deceleration a of the params: a fraction of the tilt limit's g tan(tilt).
double braking_deceleration(const MpcParams& params);

// h at MAV position p and velocity v against an obstacle at p_o moving with v_o, whose inflated
// ellipsoid is sqrt_shape (ellipsoid_sqrt_shape of chance_constraint.hpp). At the centre
// (|q| < 1e-9) the direction is undefined: the world x axis is used.
BrakingConstraintValue evaluate_braking_constraint(const Vec3& p, const Vec3& v, const Vec3& p_o,
                                                   const Vec3& v_o, const Mat3& sqrt_shape,
                                                   const BrakingParams& braking,
                                                   double deceleration_mps2);

}  // namespace dodge::plan
