#pragma once
// Parameters of the obstacle tracker and predictor, with documented defaults (paper §III-B,
// §IV-B; DESIGN.md). Defaults suit walking people seen by a D435 at 60 Hz.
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
  // √ of the white-acceleration density, horizontal. 0.3, not 0.7: far (~6 m) people's box
  // centres wander by a depth bin, which 0.7 let into the velocity (lab_two_walkers 100 runs:
  // 2 collisions, updated/coasting velocity RMSE 0.64/0.60 m/s). The cost: it lags a person
  // who turns in view (corridor's crossing walker: 4 collisions in 50 runs; seeds 41-46 give
  // 1 with 0.7, 2 with 0.5). 0.15 lagged a walker starting from rest. harness/README.md.
  double sigma_accel_xy_mps2 = 0.3;
  double sigma_accel_z_mps2 = 0.05;   // people hardly move vertically (0.2 let box-top jitter in)
  double sigma_size_rate_mps = 0.1;   // size random walk, m/√s (boxes change as people turn)
  double initial_sigma_v_xy_mps = 1.5;  // a track at birth: v = 0 with this σ (people walk ≤ ~2 m/s)
  double initial_sigma_v_z_mps = 0.3;

  // --- Coasting: what a person can do unseen ------------------------------------------------
  // The prediction handed to the planner (predictor.hpp, add_unseen_acceleration) of a track
  // that coasts (TrackStatus::Coasting: unmatched, e.g. out of the view) has the covariance of
  // this horizontal white-acceleration density, not sigma_accel_xy_mps2, since its last match.
  // 0.3 m/s²/√Hz is a filter's tuning against box noise, not what a walker does: people start,
  // stop and turn at ~1.5 m/s², and the lab's walkers leave the view while still accelerating
  // from a stand (their track coasts at 0.4-0.7 m/s for 1.2, 0.5-1.7 m off after 1.5 s with
  // σ 0.3-0.5 m). With 1.5 the position σ grows as 1.5 √(t³/3): 0.87 m at 1 s, 1.59 m at 1.5 s,
  // and the chance constraint's ellipsoid with it. The filter keeps its own Q: applied to it
  // (fdd549b, lab 100 runs) the coasting gate grew to metres and let clutter re-acquire tracks
  // (false tracks 0.33 -> 0.53 /min, corridor updated velocity RMSE 0.569 -> 0.647 m/s), for
  // lab collisions 6 -> 2 with 0.7, -> 1 with 1.5. As the planner's only (lab 100 runs /
  // corridor 50): collisions 6 -> 1 / 0 -> 0, updated-track RMSE 0.190 m / 0.529 m/s -> 0.172 /
  // 0.499 (lab), time to goal 9.14 -> 10.34 s (lab). 0: off.
  double coast_sigma_accel_xy_mps2 = 1.5;

  // --- Manoeuvres: innovation-adaptive process noise (manoeuvre.hpp) ----------------------
  // While the averaged horizontal normalised innovation (χ²(2): mean 2) is above
  // manoeuvre_nis_on (until below manoeuvre_nis_off) the track is predicted with this
  // horizontal white-acceleration density instead of sigma_accel_xy_mps2, and at the switch
  // its velocity variance gets manoeuvre_sigma_v_mps². 0 disables: OFF by default. On a
  // synthetic walker reversing every 2 s (tests) it keeps the track through the reversal (1
  // track instead of 3) and lowers the velocity RMSE within 0.5 s of it 1.39 -> 1.02 m/s, but in
  // closed loop (1.0 m/s²/√Hz, on 4.0, off 2.4, σ_v 1.0; far-cut model on) the real boxes'
  // correlated noise sets it off too often: lab 0.601 -> 0.633 m/s (collisions 2 -> 0), corridor
  // 0.999 -> 1.103 m/s (5 -> 5, deeper). harness/README.md.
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
  // at most 2 σ). 0.8 m is the width of the paper's humans (semi-axes 0.4, 0.4, 0.9). 0
  // disables the correction. Measured on the renderer's people (lab, 100 runs): the shifted
  // centre is within 0.05-0.09 m RMS of the truth at 1-5 m depth (0.10-0.34 m unshifted).
  // Off by default: it makes the tracks more accurate but the planner has fewer margins.
  // Closed loop, walkers with turn_accel 1.5 m/s² (main 5a8981f; lab 100 runs / corridor 50),
  // updated tracks' position / velocity RMSE and collisions (rows 2-4 with
  // far_cut_range_sigma_m 0.3):
  //   off (the defaults)              lab 0.175 m / 0.558 m/s, 2   corridor 0.161 / 0.611, 1
  //   0.8 along the camera's y        lab 0.160 / 0.495, 4          corridor 0.105 / 0.426, 0
  //   0.8 along the box's lateral     lab 0.123 / 0.431, 6 (false tracks 0.19 -> 0.56 /min)
  //   ... only beyond 2.5 m depth     lab 0.134 / 0.451, 5          corridor 0.150 / 0.505, 2
  //   0.8, σ only (no shift; no far σ) lab 0.157 / 0.482, 5     corridor 0.151 / 0.551, 2
  // The added collisions (lab seeds 11, 37, 43 at ~2.9 s, 82, 91, 97 at ~6.3 s) are with
  // walkers out of the view beside or below the MAV; in the two looked at (43, 97) the track
  // was coasting or already deleted (re-accelerated out of view, max_coast_s), so they need a
  // planner margin for unseen walkers more than a better filter.
  // At fdd549b with the far-cut defaults below (thickness 1.2, vertical σ 0.3), 0.8 beyond 2.5 m:
  // lab 0.407 -> 0.371 m/s, 0.192 -> 0.147 m, collisions 6 -> 3, false tracks 0.07 -> 0.14;
  // corridor 0.467 -> 0.401 m/s, 0.137 -> 0.131 m, but collisions 0 -> 1 (seed 16, 0.09 m at
  // 12.5 s, not examined); crossing 0 -> 1 collision, popout 3 -> 2, crowd_of_five 4 -> 4.
  double cut_box_nominal_width_m = 0.0;
  // The side-cut shift applies only to boxes at least this deep (Detection::p_b.x()): closer,
  // the visible part is the near surface, and moving the obstacle away from the MAV that passes
  // it costs clearance. 0: at every depth.
  double cut_box_shift_min_depth_m = 0.0;
  // Off: the centre is not moved, only its σ along the lateral axis grows by δ (the visible
  // centre is off by up to δ), so the drifting visible centre pulls the track less.
  bool cut_box_shift_centre = true;
  // Holding the update's velocity along a side-cut box's lateral axis instead (a scaled gain,
  // tried and removed): the visible centre moves at about half the obstacle's speed, so holding
  // the velocity only made it slower (90a048f, lab 100 runs, gain 0: velocity RMSE 0.400 ->
  // 0.455 m/s, collisions 0 -> 1, false tracks 0.12 -> 0.30 /min); side_cut_inner_edge
  // measures what the drift hides instead.
  // A box cut by one image side, matched to a track: its inner edge (away from the border) is
  // the obstacle's own, so it is measured as that edge + half the track's width towards the
  // hidden part (kalman.hpp, measure_side_cut_inner_edge), like the far cut's front. Unlike
  // cut_box_nominal_width_m it is applied after association with the track's own width, so
  // gating and births see the visible box. Boxes nearer than cut_box_shift_min_depth_m keep
  // their visible centre. Closed loop at 90a048f (lab 100 / corridor 50 runs), updated tracks'
  // position / velocity RMSE, collisions, false tracks:
  //   off                  lab 0.174 m / 0.400 m/s, 0, 0.12/min  corridor 0.128 / 0.408, 1, 0.07
  //   on                   lab 0.121 / 0.371, 0, 0.12            corridor 0.099 / 0.296, 0, 0.00
  //   on, not in gating    lab 0.117 / 0.352, 11 (the walkers' tracks lost their own boxes)
  //   on, beyond 2.5 m, not in gating: lab 0.147 / 0.416, 2
  // Coasting tracks too (they coast on the updated velocity): lab 0.475 -> 0.323 m, 0.449 ->
  // 0.264 m/s. With births from side-cut boxes at the inner edge as well (bound_cut_birth; the
  // default): lab 0.120 m / 0.336 m/s, 0 collisions (min separation 0.446 -> 0.622 m), false
  // tracks 0.18 /min; corridor 0.101 / 0.301, 0, 0.00; 20 runs each, collisions (off -> on):
  // crossing 1 -> 0, popout 1 -> 1, head_on 0, overtake 0, crowd_of_five 5 -> 5; velocity
  // RMSE crossing 0.572 -> 0.397, popout 0.518 -> 0.322, head_on 0.353 -> 0.275, overtake
  // 0.331 -> 0.195, crowd_of_five 0.559 -> 0.438 m/s; false tracks popout 0.29 -> 0.69, crowd
  // 0.84 -> 0.00, the others ~unchanged.
  bool side_cut_inner_edge = true;
  // A track born from a cut box starts from at least this width (cut at the left or right
  // border) or height (cut at the top or bottom, its centre moved by bound_cut_sizes as for a
  // track of that height): the visible slice is not the obstacle (lab seed 31: a person re-born
  // at 1 m from a box 0.11 m wide and 0.8 m high was planned around as a 0.11 m obstacle). A
  // person, the paper's semi-axes 0.4, 0.4, 0.9. Uncut boxes later pull the size to the truth.
  // 0 disables.
  double cut_birth_width_m = 0.8;
  double cut_birth_height_m = 1.8;
  // A box cut by the far range limit (Detection::cut.range_far) is measured as its front +
  // half the track's thickness (kalman.hpp, bound_cut_sizes); a birth from one starts from
  // cut_birth_thickness_m. The visible slab's middle wanders with the noise at the limit and
  // moves at half a person's speed as the person walks through it (tests: 0.52 -> 0.09 m/s).
  // Closed loop, seeds 1-100 / 1-50 (harness/README.md): lab updated tracks 0.196 m / 0.643
  // m/s -> 0.187 / 0.601, false tracks 0.56 -> 0.07 /min, collisions 2 -> 2; corridor 0.239 /
  // 1.099 -> 0.237 / 0.999, collisions 4 -> 5 (two grazes of < 2 cm appeared, one went).
  bool far_cut_model = true;
  // 1.2, not a person's 0.8: at the limit the depth noise (~0.1 m at 5 m) widens the visible
  // slab to up to ~1.2 m as more of the person comes into range, and a track born thinner took
  // each wider slab as its new lower bound, moving its centre (front + half of it) away at up to
  // 1.3 m/s from a standing person (lab seed 1, tests). Lab 100 runs / corridor 50 at fdd549b:
  // updated tracks' velocity RMSE 0.529 -> 0.460 / 0.569 -> 0.497 m/s (the far boxes' error
  // along the line of sight 0.44 -> 0.15 m/s RMS), position 0.190 / 0.136 m unchanged, false
  // tracks 0.33 -> 0.20 / 0 -> 0 per min, collisions 6 -> 6 / 0 -> 0.
  double cut_birth_thickness_m = 1.2;
  // σ added along the horizontal line of sight (yaw_w) to the position of a box cut by the far
  // range limit: its front, at the limit, wanders with the depth noise there (lab seed 1: a
  // person standing at ~6 m read 5.27-5.57 m in x within 0.3 s, and its track was confirmed at
  // 1.3 m/s). 0 disables. Off by default: 0.3 m alone (merged walkers, as above) gave lab
  // 0.175 m / 0.537 m/s (0.558), 2 collisions (2), but false tracks 0.19 -> 1.35 /min, and
  // corridor 0.161 / 0.587 (0.611), 0 collisions (1), goal 49 of 50 (50). At fdd549b: lab
  // 0.529 -> 0.510 m/s, collisions 6 -> 6, false tracks 0.33 -> 1.45 per min.
  double far_cut_range_sigma_m = 0.0;
  // σ added to the vertical position of a box cut by the far range limit: the visible cap of a
  // person whose back is beyond the limit is cut by the camera's depth plane, which tilts with
  // the MAV's pitch, so the cap's middle moves up and down as the MAV flies and its height grows
  // as it approaches (lab 100 runs at fdd549b: far-cut boxes carry 15 % of the updated tracks'
  // squared velocity error in vz alone, at 0.34 m/s RMS). 0 disables. Lab 100 / corridor 50
  // runs with cut_birth_thickness_m 1.2: updated velocity RMSE 0.460 -> 0.407 / 0.497 -> 0.467
  // m/s (far boxes' vz 0.34 -> 0.15 m/s RMS), position 0.190 -> 0.192 / 0.136 -> 0.137 m, false
  // tracks 0.20 -> 0.07 / 0 -> 0 per min, collisions 6 -> 6 (runs 6, 20, 38, 45, 57, 96) / 0.
  // Alone (thickness 0.8): lab 0.529 -> 0.485 m/s but 8 collisions, corridor 0.569 -> 0.554.
  // Its cost, 20 runs each: false tracks popout 0.31 -> 0.92, overtake 0 -> 0.60 per min (crowd
  // 1.02 -> 0.76); collisions and goals unchanged.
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
  // camera's view and still there: people walk out of the view, §III-B). 2 s, not 1: a MAV
  // that passes over or beside a person loses the next one below or beside its FOV for 1.5-2 s
  // before it reaches it (lab_two_walkers seeds 65, 92: walker 2 left the view at 2.5 s, its
  // track was deleted at 3.4 s and the MAV descended onto it at 4.5-5 s; 100 runs: 2 collisions
  // with 1 s, 0 with 2 s; corridor 4 -> 3; false tracks 0.56 -> 0.58 per min). The coasting
  // prediction's covariance grows meanwhile (eq. 8), and a track predicted inside the view but
  // not seen still goes after max_coast_in_fov_s.
  double max_coast_s = 2.0;
  // ... except that a track still predicted within coast_near_range_m (horizontally) of the
  // camera is kept up to max_coast_near_s: beside or below the MAV it cannot be seen again until
  // the MAV turns or climbs away (lab seeds 20, 57, 81 at fdd549b: the walker's track coasted
  // 0.05-0.5 m off, was deleted, and the MAV hit the walker 0.7-1.4 s later). Off: it did not
  // help once the planner is told the coasting uncertainty (coast_sigma_accel_xy_mps2 1.5; lab
  // 100 runs with 4 s / 2.5 m: 1 collision either way (seed 77, 0.213 m with it, 0.313 m
  // without), time to goal 11.25 s vs 10.34 s; with the noise in the filter it took lab 1 -> 0).
  // A fixed max_coast_s 3 s for every track was worse (lab 8 collisions). 0: off.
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
