#pragma once
// Innovation-adaptive process noise: a manoeuvre detector on the horizontal innovation
// (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and Navigation",
// 2001, §11.2: adjustable level process noise). The constant-velocity model's white
// acceleration (sigma_accel_xy_mps2) is kept low so that a standing or steadily walking
// person's box noise stays out of the velocity; a person who starts, stops or reverses (the
// corridor's crossing walker turns in view every 2 s, instantly in the simulator) makes the
// normalised innovation ν_xyᵀ S_xy⁻¹ ν_xy (χ²(2), mean 2 while the model holds) grow frame
// after frame. Its exponential average over manoeuvre_nis_time_s above manoeuvre_nis_on
// switches the track's horizontal process noise to manoeuvre_sigma_accel_xy_mps2 until the
// average falls below manoeuvre_nis_off (hysteresis), and at the switch adds
// manoeuvre_sigma_v_mps² to the horizontal velocity variance before that frame's update (a
// covariance reset: the velocity is re-estimated from the frames since the manoeuvre). Without
// the reset the track lost a reversing person within ~5 frames (the χ² gate closes before a
// higher Q has turned the velocity) and another track was born at v = 0 — most of the corridor's
// young-track error. Paper §III-B's filter, eqs. 6-7, with Q chosen per track.
#include "dodge/track/track.hpp"
#include "dodge/track/tracker_params.hpp"

namespace dodge {

// Books one matched frame's horizontal normalised innovation d2_xy (before its update), dt_s
// after the track's previous match (or birth): the average decays by
// exp(−dt_s / manoeuvre_nis_time_s) and takes the rest from d2_xy; then the hysteresis.
// True when the track switched to manoeuvring in this frame (the caller resets the velocity
// covariance: inflate_for_manoeuvre). Nothing, false, when manoeuvre detection is off
// (manoeuvre_sigma_accel_xy_mps2 = 0). dt_s ≥ 0.
bool manoeuvre_book(double d2_xy, double dt_s, const TrackerParams& params, Track& track);

// P_vv,xy += manoeuvre_sigma_v_mps² I (x and y velocity variances; P stays positive definite).
void inflate_for_manoeuvre(const TrackerParams& params, TrackCovariance& P);

// The horizontal white-acceleration density for predicting this track.
double sigma_accel_xy_of(const Track& track, const TrackerParams& params);

}  // namespace dodge
