#pragma once
// Data association (eq. 5): Gaussian gating of every (track, detection) pair on the
// innovation, then one global assignment (assignment.hpp) over the gated pairs.
#include "dodge/detect/detection.hpp"
#include "dodge/track/kalman.hpp"
#include "dodge/track/track.hpp"
#include "dodge/track/tracker_params.hpp"

namespace dodge {

// The detections of one frame as measurements: z, R and ln det R, and whether each one takes
// part (structure-flagged detections do not: walls are not tracked as obstacles).
struct MeasurementSet {
  int size = 0;
  MeasurementVector z[kMaxDetections];
  MeasurementCovariance r[kMaxDetections];
  double log_det_r[kMaxDetections] = {};
  bool usable[kMaxDetections] = {};
  // side_cut_inner_edge (kalman.hpp): towards the hidden part (zero: not moved), and the
  // visible width; gating moves z[j] per track as the update does.
  Vec3 inner_edge_axis[kMaxDetections];
  double visible_w[kMaxDetections] = {};
};
// False when some R is not positive definite (validated inputs always are).
// A box cut by the left or right image border keeps its visible centre here; the inner-edge
// axis (kalman.hpp, side_cut_inner_edge_axis) moves it per track.
bool make_measurements(const DetectionList& detections, const TrackerParams& params,
                       MeasurementSet& out);

// Matches so far; associate() fills in the pairs of one cascade stage.
struct Association {
  int track_to_det[kMaxTracks];
  int det_to_track[kMaxDetections];
  double d2[kMaxTracks];  // Mahalanobis distance² of each match
  int num_gated_pairs = 0;
  int num_matched = 0;
  int assignment_iterations = 0;
  void clear();
};

// Assigns the still-unmatched detections to the tracks for which eligible[i] holds.
// A pair is gated in when νᵀS⁻¹ν ≤ gate_chi2 with S = HPHᵀ + R; its cost is
// −2 ln pd (eq. 5) up to a constant: νᵀS⁻¹ν + ln det S − ln det R (≥ 0: S ≥ R).
// The tracks must already be predicted to the frame time.
Status associate(const TrackList& tracks, const bool (&eligible)[kMaxTracks],
                 const MeasurementSet& measurements, const TrackerParams& params,
                 Association& association);

}  // namespace dodge
