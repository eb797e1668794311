#pragma once
// The obstacle tracker and predictor (paper §III-B, eqs. 5-9; issue 4).
//
//   Tracker tracker(TrackerParams{});                 // defaults: walking people, D435 at 60 Hz
//   tracker.update(detections, pose, intrinsics, w, h);      // every depth frame
//   tracker.select_relevant(t, N, dt, mav_p_w, obstacles);   // every MPC step: K closest
//   tracker.predict(t, N, dt, all);                          // every confirmed track (logging)
//
// update(): the frame time is camera_pose.t_s — the pose the detector used for eq. 4 — and every
// detection must carry that time (±1 µs). Each frame: every track is predicted to the frame time
// with its own Δt (kalman.hpp); confirmed/coasting tracks are associated first, tentative tracks
// take the rest (association.hpp: χ² gate on S = HPHᵀ + R, Hungarian assignment); matched tracks
// are updated; the life cycle books hits and misses (lifecycle.hpp); expired tracks are deleted;
// unmatched detections start tentative tracks, closest to the camera first. Structure-flagged
// detections are ignored. A repeated timestamp is a duplicate frame: nothing changes, Ok,
// info().repeated_timestamp. A time going backwards, or any invalid input, is InvalidInput with
// no change at all (tracks and info). More tracks than kMaxTracks: the closest to the camera
// are kept and CapacityExceeded is returned (the frame is otherwise fully processed).
//
// Everything is static: a Tracker is ~35 kB and may live in static storage; no call allocates.
#include "dodge/detect/detection.hpp"
#include "dodge/prediction.hpp"
#include "dodge/status.hpp"
#include "dodge/track/field_of_view.hpp"
#include "dodge/track/track.hpp"
#include "dodge/track/tracker_params.hpp"
#include "dodge/types.hpp"

namespace dodge {

// Which confirmed tracks select_relevant ranks: all of them; all but the settled static ones
// (settled_static, track.hpp), when those reach the planner another way (the static map); or
// the others first and the settled static ones only in the slots they leave (DynamicFirst: a
// pillar keeps its chance row and potential, which hold the MAV farther from it than the map's
// faces, while no walker needs the slot).
enum class RelevantTracks : unsigned char { All = 0, DynamicOnly, DynamicFirst };

// A rule that keeps a confirmed track out of select_relevant's ranking altogether, so the slot
// it would have taken goes to the next track (the pipeline leaves pieces of mapped walls to the
// static map). Called once per confirmed track; must not change anything.
class TrackExclusion {
 public:
  virtual bool excludes(const Track& track) const = 0;

 protected:
  ~TrackExclusion() = default;
};

struct TrackerInfo {
  double t_s = 0.0;           // frame time of the latest update
  double dt_s = 0.0;          // time since the previous frame (0 for the first)
  long frames = 0;            // frames processed (repeated timestamps not counted)
  bool repeated_timestamp = false;  // the latest call repeated the previous frame time
  int num_detections = 0;     // in the latest frame
  int num_structure_ignored = 0;
  int num_gated_pairs = 0;    // (track, detection) pairs inside the gate
  int num_matched = 0;
  int num_births = 0;
  int num_deleted = 0;        // expired this frame (capacity evictions not included)
  int num_births_rejected = 0;  // detections not tracked for lack of capacity
  int num_evicted = 0;        // tracks removed to make room for closer detections
  int num_tentative = 0;
  int num_confirmed = 0;      // confirmed and matched
  int num_coasting = 0;       // confirmed, unmatched
  int assignment_iterations = 0;
  int numerical_failures = 0;  // updates skipped because S was not positive definite
};

class Tracker {
 public:
  explicit Tracker(const TrackerParams& params = TrackerParams{});

  // Ok, or InvalidInput when the parameters failed validate(); then every call is refused.
  Status init_status() const { return init_status_; }

  // One depth frame (see the header comment). image_width/height: the depth image's size, for
  // the field-of-view test of unmatched tracks.
  Status update(const DetectionList& detections, const PoseEstimate& camera_pose,
                const CameraIntrinsics& intrinsics, int image_width, int image_height);

  // Every confirmed (or coasting) track predicted for stages k = 0..num_stages at t_s + k dt_s
  // (predictor.hpp: eqs. 8, 9), in track order. InvalidInput (out untouched) for a non-finite
  // t_s, num_stages ∉ [1, kMaxHorizon] or dt_s ≤ 0, or before any update.
  Status predict(double t_s, int num_stages, double dt_s, PredictedTrackList& out) const;

  // The k confirmed tracks with the smallest predicted clearance to the MAV over the horizon
  // (selection.hpp), closest first, ties by id. `mav`: one position or one per stage 0..N.
  // InvalidInput (out untouched) as predict(), or for k ∉ [1, kMaxMpcObstacles], an empty,
  // non-finite or wrongly sized path (size must be 1 or num_stages + 1). `which` leaves out
  // the tracks settled_static(track, settled_static_age_s) when DynamicOnly, ranks them after
  // every other track when DynamicFirst. A track that `exclude` excludes is not ranked.
  Status select_relevant(double t_s, int num_stages, double dt_s, const MavPath& mav, int k,
                         PredictedObstacleList& out,
                         RelevantTracks which = RelevantTracks::All,
                         double settled_static_age_s = 0.0,
                         const TrackExclusion* exclude = nullptr) const;
  // The same for a MAV held at mav_p_w and k = params().num_relevant.
  Status select_relevant(double t_s, int num_stages, double dt_s, const Vec3& mav_p_w,
                         PredictedObstacleList& out) const;

  const TrackList& tracks() const { return tracks_; }
  const TrackerInfo& info() const { return info_; }
  const TrackerParams& params() const { return params_; }
  // Forgets every track and the time; keeps the parameters and the id counter.
  void reset();

 private:
  Status validate_frame(const DetectionList& detections, const PoseEstimate& camera_pose,
                        const CameraIntrinsics& intrinsics, int image_width,
                        int image_height) const;
  Status validate_prediction(double t_s, int num_stages, double dt_s) const;
  int take_next_id();
  // Track i is behind a nearer confirmed track, as seen from the camera (so not expected to be
  // detected: occlusions in crossings do not count as misses in view).
  bool hidden_by_nearer_track(int i, const CameraView& view) const;

  TrackerParams params_;
  Status init_status_ = Status::Ok;
  TrackList tracks_;
  TrackerInfo info_;
  bool has_time_ = false;
  double last_t_s_ = 0.0;
  int next_id_ = 1;
};

}  // namespace dodge
