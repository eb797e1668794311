#pragma once
// The Kalman filter of one track (paper §III-B): state x = [p v s] (9) in the world frame,
// constant-velocity motion with white acceleration, a random walk on size, and the
// measurement z = [p_W, s] with R = blockdiag(Σp_W, Σs) from the detector (eq. 4, erratum 1).
#include <Eigen/Cholesky>

#include "dodge/detect/detection.hpp"
#include "dodge/track/track.hpp"
#include "dodge/track/tracker_params.hpp"

namespace dodge {

// z = [p_W, (l, w, h)] of one detection.
MeasurementVector measurement_of(const Detection& detection);
// R = blockdiag(Σp_W, Σs); a box cut by the image border or the range limit (Detection::cut)
// gets params.cut_box_size_sigma_m² added to its size variances, and one cut by the far range
// limit params.far_cut_vertical_sigma_m² to its vertical position.
MeasurementCovariance measurement_covariance_of(const Detection& detection,
                                                const TrackerParams& params);

// Which image side cuts the box (the detector's BoxCut): +1 its left (the hidden part lies
// towards the camera's +y), −1 its right, 0 neither or both (then no side is the obstacle's
// own edge).
int side_cut_of(const BoxCut& cut);

// A cut box's extent along its cut axis is a lower bound, not a measurement: a person half in
// view is not half as wide. Repeated at 60 Hz, even with cut_box_size_sigma_m the cut sizes
// shrink the track's size (and its eq. 9 ellipsoid) within a few tenths of a second. So for the
// track it is matched to, a box cut at the left/right border measures its width as
// max(visible, track's width), one cut at the top/bottom its height as max(visible, track's
// height), and the latter's vertical centre is moved to the uncut edge ∓ half that height (the
// top edge of a person whose feet are below the image is the person's own). Which edges are
// cut is the detector's Detection::cut. A box cut by the far range limit (cut.range_far: its
// depth bins reach the U-depth map's last one) measures its thickness as
// max(visible, track's thickness) and its centre is moved along the line of sight (yaw_w) to
// its front + half that thickness: the front is the obstacle's, the back is the limit's, and
// the visible slab's middle wanders with the noise at the limit
// (docs/tuning.md "2026-12-14: far-cut measurement model, on").
void bound_cut_sizes(const Detection& detection, const TrackerParams& params, const TrackVector& x,
                     MeasurementVector& z);

// A birth's measurement from a cut box: bound_cut_sizes against a prior track of thickness
// cut_birth_thickness_m, width cut_birth_width_m and height cut_birth_height_m
// (tracker_params.hpp).
void bound_cut_birth(const Detection& detection, const TrackerParams& params,
                     MeasurementVector& z);

// Q(Δt): per axis the continuous white-acceleration block σ_a² [Δt³/3 Δt²/2; Δt²/2 Δt] for
// (p, v), and σ_s² Δt for the size. σ_a: sigma_accel_xy_mps2 (or the given horizontal one),
// sigma_accel_z_mps2.
TrackCovariance process_noise(double dt_s, const TrackerParams& params);
TrackCovariance process_noise(double dt_s, const TrackerParams& params, double sigma_accel_xy);

// x ← F x, P ← F P Fᵀ + Q with F = [I ΔtI 0; 0 I 0; 0 0 I]. Δt ≥ 0.
void kalman_predict(double dt_s, const TrackerParams& params, TrackVector& x, TrackCovariance& P);
// The same with the horizontal white-acceleration density given (manoeuvre.hpp).
void kalman_predict(double dt_s, const TrackerParams& params, double sigma_accel_xy,
                    TrackVector& x, TrackCovariance& P);

// The innovation ν = z − Hx and S = HPHᵀ + R of one (track, detection) pair, factorised.
struct Innovation {
  MeasurementVector nu = MeasurementVector::Zero();
  Eigen::LLT<MeasurementCovariance> s_llt;
  double d2 = 0.0;        // νᵀS⁻¹ν, the Mahalanobis distance² (the exponent of eq. 5)
  double d2_xy = 0.0;     // the same for the horizontal position alone (ν_xyᵀ S_xy⁻¹ ν_xy)
  double log_det_s = 0.0; // ln det S (the normaliser of eq. 5)
};
// False when S is not positive definite (it always is for validated inputs).
bool compute_innovation(const TrackVector& x, const TrackCovariance& P,
                        const MeasurementVector& z, const MeasurementCovariance& R,
                        Innovation& out);

// The update with gain K = PHᵀS⁻¹, P in Joseph form (stays symmetric positive definite).
void kalman_update(const Innovation& innovation, const MeasurementCovariance& R, TrackVector& x,
                   TrackCovariance& P);
// The axis along which a box's visible centre drifts when one image side cuts it: its lateral
// axis (left of yaw_w), the one eq. 2 measures its width along; zero when side_cut_of is 0.
Vec3 side_cut_lateral_axis(const Detection& detection);
// With params.side_cut_inner_edge, a box cut by one image side (side_cut_of ≠ 0) at least
// cut_box_shift_min_depth_m deep: its centre is moved by ½ (max(w_visible, w_track) − w_visible)
// along side · side_cut_lateral_axis, towards the hidden part, so the measurement is the uncut
// edge + half the track's width. Nothing else changes.
void measure_side_cut_inner_edge(const Detection& detection, const TrackerParams& params,
                                 const TrackVector& x, MeasurementVector& z);
// The same in two parts, for association (association.cpp): the direction towards the hidden
// part (side · side_cut_lateral_axis, or zero when nothing is moved), and the move itself
// (none for a zero axis).
Vec3 side_cut_inner_edge_axis(const Detection& detection, const TrackerParams& params);
void shift_to_inner_edge(const Vec3& axis, double visible_w, const TrackVector& x,
                         MeasurementVector& z);

// A new track from one detection: p and s measured, v = 0 with the initial velocity σ.
void kalman_initialise(const MeasurementVector& z, const MeasurementCovariance& R,
                       const TrackerParams& params, TrackVector& x, TrackCovariance& P);

}  // namespace dodge
