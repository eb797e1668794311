#include "dodge/track/tracker.hpp"

#include <climits>
#include <cmath>

#include "dodge/math/symmetric.hpp"
#include "dodge/track/association.hpp"
#include "dodge/track/field_of_view.hpp"
#include "dodge/track/kalman.hpp"
#include "dodge/track/lifecycle.hpp"
#include "dodge/track/manoeuvre.hpp"
#include "dodge/track/predictor.hpp"
#include "dodge/track/selection.hpp"
#include "dodge/validate.hpp"

namespace dodge {

namespace {

constexpr double kDetectionTimeTolerance_s = 1e-6;

bool valid_detection(const Detection& d) {
  if (!std::isfinite(d.t_s) || !std::isfinite(d.yaw_w)) return false;
  if (!all_finite(d.p_w) || !all_finite(d.size_w)) return false;
  if (!(d.size_w.minCoeff() >= 0.0)) return false;
  return is_covariance(d.sigma_p_w) && is_covariance(d.sigma_s);
}

// Closest to the camera first; ties by detection index.
int sort_by_distance(const int* items, int count, const double* distance, int* order) {
  for (int n = 0; n < count; ++n) {
    const int item = items[n];
    int pos = n;
    while (pos > 0 && distance[order[pos - 1]] > distance[item]) {
      order[pos] = order[pos - 1];
      --pos;
    }
    order[pos] = item;
  }
  return count;
}

// The track farthest from the camera (the least relevant); ties: the youngest (last) one.
int farthest_track(const TrackList& tracks, const Vec3& camera_p_w, double& distance) {
  int worst = -1;
  distance = -1.0;
  for (int i = 0; i < tracks.size(); ++i) {
    const double d = (tracks[i].p_w() - camera_p_w).norm();
    if (d >= distance) {
      distance = d;
      worst = i;
    }
  }
  return worst;
}

}  // namespace

Tracker::Tracker(const TrackerParams& params) : params_(params) {
  init_status_ = validate(params);
}

void Tracker::reset() {
  tracks_.clear();
  info_ = TrackerInfo{};
  has_time_ = false;
  last_t_s_ = 0.0;
}

bool Tracker::hidden_by_nearer_track(int i, const CameraView& view) const {
  const Track& track = tracks_[i];
  for (int k = 0; k < tracks_.size(); ++k) {
    if (k == i || !tracks_[k].confirmed()) continue;
    if (occludes(tracks_[k].p_w(), 0.5 * tracks_[k].size()(1), track.p_w(), 0.5 * track.size()(1),
                 view))
      return true;
  }
  return false;
}

int Tracker::take_next_id() {
  const int id = next_id_;
  next_id_ = next_id_ == INT_MAX ? 1 : next_id_ + 1;
  return id;
}

Status Tracker::validate_frame(const DetectionList& detections, const PoseEstimate& pose,
                               const CameraIntrinsics& intrinsics, int width, int height) const {
  if (init_status_ != Status::Ok) return Status::InvalidInput;
  if (validate(pose) != Status::Ok || validate(intrinsics) != Status::Ok)
    return Status::InvalidInput;
  if (width < 1 || width > kMaxImageWidth || height < 1 || height > kMaxImageHeight)
    return Status::InvalidInput;
  for (const Detection& d : detections) {
    if (!valid_detection(d)) return Status::InvalidInput;
    if (!(std::fabs(d.t_s - pose.t_s) <= kDetectionTimeTolerance_s)) return Status::InvalidInput;
  }
  if (has_time_ && pose.t_s < last_t_s_) return Status::InvalidInput;  // time went backwards
  return Status::Ok;
}

Status Tracker::update(const DetectionList& detections, const PoseEstimate& pose,
                       const CameraIntrinsics& intrinsics, int width, int height) {
  if (validate_frame(detections, pose, intrinsics, width, height) != Status::Ok)
    return Status::InvalidInput;
  MeasurementSet measurements;
  if (!make_measurements(detections, params_, measurements))
    return Status::InvalidInput;

  const double t = pose.t_s;
  if (has_time_ && t == last_t_s_) {  // a duplicate frame: its detections are already fused
    info_.repeated_timestamp = true;
    return Status::Ok;
  }
  const double frame_dt = has_time_ ? t - last_t_s_ : 0.0;

  TrackerInfo info;
  info.t_s = t;
  info.dt_s = frame_dt;
  info.frames = info_.frames + 1;
  info.num_detections = detections.size();
  for (const Detection& d : detections)
    if (d.structure) ++info.num_structure_ignored;

  // Predict every track to the frame time (its own Δt: tracks are born at different frames).
  for (Track& track : tracks_) {
    kalman_predict(t - track.t_s, params_, sigma_accel_xy_of(track, params_), track.x, track.P);
    track.t_s = t;
  }

  // Associate: confirmed tracks first, tentative tracks take the remaining detections, so a
  // clutter-born tentative track never takes a person's detection from the person's track.
  Association association;
  association.clear();
  bool eligible[kMaxTracks] = {};
  for (int i = 0; i < tracks_.size(); ++i) eligible[i] = tracks_[i].confirmed();
  Status status = associate(tracks_, eligible, measurements, params_, association);
  if (status != Status::Ok) return status;
  for (int i = 0; i < tracks_.size(); ++i) eligible[i] = !tracks_[i].confirmed();
  status = associate(tracks_, eligible, measurements, params_, association);
  if (status != Status::Ok) return status;
  info.num_gated_pairs = association.num_gated_pairs;
  info.num_matched = association.num_matched;
  info.assignment_iterations = association.assignment_iterations;

  // Kalman update of the matched tracks; book the frame in every track's life cycle.
  const CameraView view = make_camera_view(pose, intrinsics, width, height);
  for (int i = 0; i < tracks_.size(); ++i) {
    Track& track = tracks_[i];
    const int j = association.track_to_det[i];
    bool matched = false;
    const bool trial = track.status == TrackStatus::Coasting && track.consecutive_hits > 0;
    if (j >= 0) {
      Innovation innovation;
      MeasurementVector z = measurements.z[j];
      bound_cut_sizes(detections[j], params_, track.x, z);
      // As association gated it (the axis and visible width it recorded).
      shift_to_inner_edge(measurements.inner_edge_axis[j], measurements.visible_w[j], track.x, z);
      bool ok = compute_innovation(track.x, track.P, z, measurements.r[j], innovation);
      if (ok && track.status == TrackStatus::Coasting && !trial) {  // a re-acquisition attempt
        track.trial_x = track.x;
        track.trial_P = track.P;
        track.trial_t_s = t;
      }
      // A manoeuvre starting in this frame: reset the velocity covariance before the update.
      if (ok && manoeuvre_book(innovation.d2_xy, t - track.last_matched_t_s, params_, track)) {
        inflate_for_manoeuvre(params_, track.P);
        ok = compute_innovation(track.x, track.P, z, measurements.r[j], innovation);
      }
      if (ok) {
        kalman_update(innovation, measurements.r[j], track.x, track.P);
        track.yaw_w = detections[j].yaw_w;
        track.last_d2 = association.d2[i];
        matched = true;
      } else {
        ++info.numerical_failures;
      }
    }
    if (!matched && trial) {  // the attempt failed: back to the coasting prediction
      track.x = track.trial_x;
      track.P = track.trial_P;
      kalman_predict(t - track.trial_t_s, params_, sigma_accel_xy_of(track, params_), track.x,
                     track.P);
    }
    const bool in_view = track.confirmed() && in_field_of_view(track.p_w(), view, params_) &&
                         !hidden_by_nearer_track(i, view);
    lifecycle_frame(matched, in_view, t, frame_dt, params_, track);
    update_motion_label(params_, track);
  }

  // Delete the expired tracks (erase keeps the others in id order).
  for (int i = tracks_.size() - 1; i >= 0; --i) {
    if (lifecycle_expired(tracks_[i], params_)) {
      tracks_.erase_at(i);
      ++info.num_deleted;
    }
  }

  // Births from the unmatched detections, closest to the camera first. When full, a detection
  // closer than the farthest track replaces it: the closest obstacles matter most to the MPC.
  int unmatched[kMaxDetections];
  double distance[kMaxDetections];
  int num_unmatched = 0;
  for (int j = 0; j < detections.size(); ++j) {
    distance[j] = (detections[j].p_w - pose.p_w).norm();
    if (measurements.usable[j] && association.det_to_track[j] < 0) unmatched[num_unmatched++] = j;
  }
  int order[kMaxDetections];
  sort_by_distance(unmatched, num_unmatched, distance, order);
  for (int n = 0; n < num_unmatched; ++n) {
    const int j = order[n];
    if (tracks_.full()) {
      double worst_distance = 0.0;
      const int worst = farthest_track(tracks_, pose.p_w, worst_distance);
      if (!(distance[j] < worst_distance)) {
        ++info.num_births_rejected;
        continue;
      }
      tracks_.erase_at(worst);
      ++info.num_evicted;
    }
    Track track;
    MeasurementVector z = measurements.z[j];
    bound_cut_birth(detections[j], params_, z);
    kalman_initialise(z, measurements.r[j], params_, track.x, track.P);
    lifecycle_birth(take_next_id(), t, detections[j].yaw_w, track);
    tracks_.push_back(track);
    ++info.num_births;
  }

  for (const Track& track : tracks_) {
    if (track.status == TrackStatus::Tentative) ++info.num_tentative;
    if (track.status == TrackStatus::Confirmed) ++info.num_confirmed;
    if (track.status == TrackStatus::Coasting) ++info.num_coasting;
  }
  info_ = info;
  has_time_ = true;
  last_t_s_ = t;
  if (info.num_births_rejected > 0 || info.num_evicted > 0) return Status::CapacityExceeded;
  if (info.numerical_failures > 0) return Status::NumericalFailure;
  return Status::Ok;
}

Status Tracker::validate_prediction(double t_s, int num_stages, double dt_s) const {
  if (init_status_ != Status::Ok || !has_time_) return Status::InvalidInput;
  if (!std::isfinite(t_s) || num_stages < 1 || num_stages > kMaxHorizon) return Status::InvalidInput;
  if (!std::isfinite(dt_s) || !(dt_s > 0.0)) return Status::InvalidInput;
  return Status::Ok;
}

Status Tracker::predict(double t_s, int num_stages, double dt_s, PredictedTrackList& out) const {
  if (validate_prediction(t_s, num_stages, dt_s) != Status::Ok) return Status::InvalidInput;
  out.clear();
  for (const Track& track : tracks_) {
    if (!track.confirmed()) continue;
    out.resize(out.size() + 1);
    const Status status = predict_obstacle(track, t_s, num_stages, dt_s, params_, out.back());
    if (status != Status::Ok) return status;
  }
  return Status::Ok;
}

Status Tracker::select_relevant(double t_s, int num_stages, double dt_s, const MavPath& mav,
                                int k, PredictedObstacleList& out,
                                RelevantTracks which, double settled_static_age_s,
                                const TrackExclusion* exclude) const {
  if (validate_prediction(t_s, num_stages, dt_s) != Status::Ok) return Status::InvalidInput;
  if (k < 1 || k > kMaxMpcObstacles) return Status::InvalidInput;
  if (mav.size() != 1 && mav.size() != num_stages + 1) return Status::InvalidInput;
  for (const Vec3& p : mav)
    if (!all_finite(p)) return Status::InvalidInput;
  out.clear();
  SelectionKey keys[kMaxMpcObstacles] = {};
  PredictedObstacle candidate;
  for (const Track& track : tracks_) {
    if (!track.confirmed()) continue;
    if (exclude != nullptr && exclude->excludes(track)) continue;
    const bool settled = which != RelevantTracks::All && settled_static(track, settled_static_age_s);
    if (settled && which == RelevantTracks::DynamicOnly) continue;
    const Status status = predict_obstacle(track, t_s, num_stages, dt_s, params_, candidate);
    if (status != Status::Ok) return status;
    // DynamicFirst: a settled track only takes a slot no other track wants, ranked among its
    // kind by clearance.
    const SelectionKey key{settled ? 1 : 0, predicted_clearance(candidate, mav)};
    offer_ranked(candidate, key, k, out, keys);
  }
  return Status::Ok;
}

Status Tracker::select_relevant(double t_s, int num_stages, double dt_s, const Vec3& mav_p_w,
                                PredictedObstacleList& out) const {
  MavPath mav;
  mav.push_back(mav_p_w);
  return select_relevant(t_s, num_stages, dt_s, mav, params_.num_relevant, out);
}

}  // namespace dodge
