#pragma once
// Parameters of the obstacle tracker and predictor, with documented defaults (paper §III-B,
// §IV-B; docs/design.md "Tracker"). Defaults suit walking people seen by a D435 at 60 Hz.
#include "dodge/status.hpp"

namespace dodge {

// How predict() propagates the position covariance over the MPC horizon.
enum class PredictionCovariance : unsigned char {
  // Eq. 8 with erratum 2: Σ_o^{k+1} = Σ_o^k + Σ_{o,v} Δt², Σ_{o,v} constant and bounded (§IV-B).
  // Grows linearly in k. The paper's planner is tuned to this; it is the default.
  PaperEq8 = 0,
  // Exact Kalman propagation of the position block under constant velocity and white
  // acceleration: Σ_p(t) = Σ_p + t(Σ_pv + Σ_vp) + t² Σ_v + Q_pp(t), with Σ_v bounded the same way.
  // Grows with t² to t³: honest but conservative (σ ≈ 0.8 m at 1.5 s for σ_v = 0.5 m/s).
  ExactKalman,
};

struct TrackerParams {
  // --- Motion model: constant velocity, white acceleration; random walk on size -------------
  // √ of the white-acceleration density, horizontal, m/s²/√Hz. Low enough that a far
  // person's box centre wandering by a depth bin stays out of the velocity, high enough to
  // follow a walker starting from rest; the price is lag when a person turns in view
  // (docs/tuning.md "2026-12-14: white-acceleration density 0.3 / 0.05").
  double sigma_accel_xy_mps2 = 0.3;
  double sigma_accel_z_mps2 = 0.05;   // people hardly move vertically; more lets box-top jitter in
  double sigma_size_rate_mps = 0.1;   // size random walk, m/√s (boxes change as people turn)
  double initial_sigma_v_xy_mps = 1.5;  // a track at birth: v = 0 with this σ (people walk ≤ ~2 m/s)
  double initial_sigma_v_z_mps = 0.3;

  // --- Coasting: what a person can do unseen ------------------------------------------------
  // The prediction handed to the planner (predictor.hpp, add_unseen_acceleration) of a track
  // that coasts (TrackStatus::Coasting: unmatched, e.g. out of the view) has the covariance of
  // this horizontal white-acceleration density, not sigma_accel_xy_mps2, since its last match.
  // m/s²/√Hz. sigma_accel_xy_mps2 is a filter's tuning against box noise, not what a walker
  // does: people start, stop and turn at ~1.5 m/s², also out of view. The position σ then grows
  // as 1.5 √(t³/3) (0.87 m at 1 s, 1.59 m at 1.5 s), and the chance constraint's ellipsoid with
  // it. The filter keeps its own Q, so its association gate does not grow with this. 0: off.
  // docs/design.md "Planner-side coasting noise";
  // docs/tuning.md "2026-12-14: coasting noise for the planner only"
  double coast_sigma_accel_xy_mps2 = 1.5;

  // --- Manoeuvres: innovation-adaptive process noise (manoeuvre.hpp) ----------------------
  // While the averaged horizontal normalised innovation (χ²(2): mean 2) is above
  // manoeuvre_nis_on (until below manoeuvre_nis_off) the track is predicted with this
  // horizontal white-acceleration density instead of sigma_accel_xy_mps2, and at the switch
  // its velocity variance gets manoeuvre_sigma_v_mps². 0 disables (the default): it keeps a
  // track through a sharp reversal, but the real boxes' correlated noise sets it off too often
  // (docs/tuning.md "2026-12-14: manoeuvre detector, off"). A user tracking obstacles that
  // reverse sharply in view would turn it on.
  double manoeuvre_sigma_accel_xy_mps2 = 0.0;
  double manoeuvre_nis_on = 6.0;
  double manoeuvre_nis_off = 3.0;
  double manoeuvre_nis_time_s = 0.05;  // time constant of the average (3 frames at 60 Hz)
  double manoeuvre_sigma_v_mps = 1.0;  // velocity σ added at the switch (people: ±1.2 m/s)

  // --- Association (eq. 5) ------------------------------------------------------------------
  // Gate on the Mahalanobis distance² of the 6-D innovation [p s] with S = HPHᵀ + R:
  // 22.46 is the χ²(6) 99.9 % quantile, so a true match is rejected once in a thousand frames.
  double gate_chi2 = 22.458;
  // Size σ added to detections whose box touches the image border or the depth-range limit:
  // their size is cut, so it must not pull the estimate or break the gate.
  double cut_box_size_sigma_m = 0.5;
  // A box cut by the left or right image border (and only there: a box reaching both sides is
  // left alone) is centred on its visible columns, which move into the view with the border,
  // not with the obstacle: a person walking in at 1.2 m/s shows a centre moving at ~0.6 m/s
  // until fully in view, and the camera's yaw drags it too. Its inner edge — the side away
  // from the border — is the obstacle's own, so the measured centre is moved half of
  // (cut_box_nominal_width_m − visible width) towards the hidden part, along the box's own
  // lateral axis (left of its line of sight yaw_w: the axis of eq. 2's width), and gets half
  // that shift as its σ along the same axis only (a narrower obstacle is then over-corrected by
  // at most 2 σ). 0.8 m would be the width of the paper's humans (semi-axes 0.4, 0.4, 0.9).
  // 0 (the default) disables it: side_cut_inner_edge below measures the same edge with the
  // track's own width; this fixed-width form made tracks more accurate but cost clearance in
  // closed loop (docs/tuning.md "2026-12-14: side-cut centre shift, off").
  double cut_box_nominal_width_m = 0.0;
  // The side-cut shift applies only to boxes at least this deep (Detection::p_b.x()): closer,
  // the visible part is the near surface, and moving the obstacle away from the MAV that passes
  // it costs clearance. 0: at every depth.
  double cut_box_shift_min_depth_m = 0.0;
  // Off: the centre is not moved, only its σ along the lateral axis grows by δ (the visible
  // centre is off by up to δ), so the drifting visible centre pulls the track less.
  bool cut_box_shift_centre = true;
  // A box cut by one image side, matched to a track: its inner edge (away from the border) is
  // the obstacle's own, so it is measured as that edge + half the track's width towards the
  // hidden part (kalman.hpp, measure_side_cut_inner_edge), like the far cut's front. Unlike
  // cut_box_nominal_width_m it uses each track's own width, pair by pair, in gating and in the
  // update alike; a birth from a side-cut box starts at its inner edge too (bound_cut_birth).
  // Boxes nearer than cut_box_shift_min_depth_m keep their visible centre. The default: it lowers the tracking error of side-cut obstacles
  // and of their coasting tracks (docs/tuning.md "2026-12-14: side-cut inner edge, on").
  bool side_cut_inner_edge = true;
  // A track born from a cut box starts from at least this width (cut at the left or right
  // border) or height (cut at the top or bottom, its centre moved by bound_cut_sizes as for a
  // track of that height): the visible slice is not the obstacle, and a track born 0.11 m wide
  // is planned around as a 0.11 m obstacle. A person: the paper's semi-axes 0.4, 0.4, 0.9.
  // Uncut boxes later pull the size to the truth. 0 disables.
  double cut_birth_width_m = 0.8;
  double cut_birth_height_m = 1.8;
  // A box cut by the far range limit (Detection::cut.range_far) is measured as its front +
  // half the track's thickness (kalman.hpp, bound_cut_sizes); a birth from one starts from
  // cut_birth_thickness_m. The visible slab's middle wanders with the noise at the limit and
  // moves at half a person's speed as the person walks through it; the front moves with the
  // person (docs/design.md "Measurement model for cut boxes").
  bool far_cut_model = true;
  // Metres; more than a person's 0.8 m: at the limit the depth noise (~0.1 m at 5 m) widens the
  // visible slab to up to ~1.2 m as more of the person comes into range, and a track born
  // thinner takes each wider slab as its new lower bound, moving its centre away from a
  // standing person (docs/tuning.md "2026-12-14: far-cut birth thickness 1.2 m").
  double cut_birth_thickness_m = 1.2;
  // σ added along the horizontal line of sight (yaw_w) to the position of a box cut by the far
  // range limit: its front, at the limit, wanders with the depth noise there. 0 disables (the
  // default): it lowers the velocity error a little but multiplies the false tracks
  // (docs/tuning.md "2026-12-14: far-cut range sigma, off"); a camera with more noise at its
  // range limit than the D435 would turn it on.
  double far_cut_range_sigma_m = 0.0;
  // σ added to the vertical position of a box cut by the far range limit: the visible cap of a
  // person whose back is beyond the limit is cut by the camera's depth plane, which tilts with
  // the MAV's pitch, so the cap's middle moves up and down as the MAV flies and its height grows
  // as it approaches: without it that motion enters the track's vz (docs/tuning.md
  // "2026-12-14: far-cut vertical sigma 0.3 m"). Metres; 0 disables.
  double far_cut_vertical_sigma_m = 0.3;

  // --- Life cycle ---------------------------------------------------------------------------
  // Tentative -> confirmed after M matched frames of the last N. 8 of 10 at 60 Hz confirms a
  // person after 8 frames (0.12 s) and keeps a clutter point (~5 % gate hit rate per frame at
  // 2 false detections per frame) from ever being confirmed (p ≈ 1e-7 per birth).
  int confirm_hits = 8;     // M
  int confirm_window = 10;  // N (≤ 32)
  // A tentative track is deleted after more consecutive misses than N − M (it cannot reach
  // M of N any more), or when it is older than 3 N frames without being confirmed.
  // A confirmed track is deleted when unmatched for longer than this (it may be outside the
  // camera's view and still there: people walk out of the view, §III-B). 2 s: a MAV that
  // passes over or beside a person loses the next one below or beside its FOV for 1.5-2 s
  // before it reaches it (docs/tuning.md "2026-12-14: coast 2 s"). The coasting prediction's
  // covariance grows meanwhile (eq. 8), and a track predicted inside the view but not seen
  // still goes after max_coast_in_fov_s.
  double max_coast_s = 2.0;
  // ... except that a track still predicted within coast_near_range_m (horizontally) of the
  // camera is kept up to max_coast_near_s: beside or below the MAV it cannot be seen again until
  // the MAV turns or climbs away. 0: off (the default): with the planner told the coasting
  // uncertainty (coast_sigma_accel_xy_mps2) it no longer helped and slowed the flight
  // (docs/tuning.md "2026-12-14: near-camera coast, off"). A user without the coasting noise
  // would turn it on.
  double max_coast_near_s = 0.0;
  double coast_near_range_m = 2.5;
  // A coasting track is re-acquired (back to confirmed, its coast timers reset) only after this
  // many consecutive matches: its gate grows while it coasts, and one stray clutter point in
  // it must not keep a vanished obstacle alive.
  int reacquire_hits = 3;
  // ... or, sooner, when unmatched for this long while predicted inside the FOV and range,
  // where the detector should have seen it. Longer than a crossing occlusion (~0.4 s).
  double max_coast_in_fov_s = 0.5;
  double fov_max_range_m = 5.0;   // D435 usable depth range (paper §V-A)
  double fov_min_range_m = 0.3;   // closer than this the D435 sees nothing
  double fov_margin_px = 10.0;    // the centre must be this far inside the image to count

  // --- Static/dynamic label (hysteresis on the horizontal speed estimate) -------------------
  double dynamic_speed_on_mps = 0.4;
  double dynamic_speed_off_mps = 0.2;

  // --- Prediction (eqs. 8, 9) ---------------------------------------------------------------
  // §IV-B: the velocity covariance used in prediction is bounded; its eigenvalues are clamped
  // to this σ² (the paper measured velocity errors up to ~0.5 m/s).
  double max_sigma_v_mps = 0.5;
  PredictionCovariance prediction_covariance = PredictionCovariance::PaperEq8;
  double min_size_m = 0.05;  // smallest box side handed to the planner (a size estimate ≥ 0)

  // --- Selection -----------------------------------------------------------------------------
  int num_relevant = 2;  // K obstacles fed to the MPC (paper: 2; at most kMaxMpcObstacles)
};

// Finite positive values, 1 ≤ M ≤ N ≤ 32, off < on speeds, min < max range, 1 ≤ K ≤ 8.
Status validate(const TrackerParams& params);

}  // namespace dodge
