#pragma once
// One tracked obstacle (paper §III-B): the Kalman state [p v s] in the world frame with its
// covariance, plus the life-cycle bookkeeping. The harness logs these fields to CSV.
#include <Eigen/Core>
#include <cstdint>

#include "dodge/capacity.hpp"
#include "dodge/fixed_vector.hpp"
#include "dodge/types.hpp"

namespace dodge {

inline constexpr int kTrackStateDim = 9;        // x = [p(3) v(3) s(3)]
inline constexpr int kTrackMeasurementDim = 6;  // z = [p(3) s(3)]
using TrackVector = Eigen::Matrix<double, kTrackStateDim, 1>;
using TrackCovariance = Eigen::Matrix<double, kTrackStateDim, kTrackStateDim>;
using MeasurementVector = Eigen::Matrix<double, kTrackMeasurementDim, 1>;
using MeasurementCovariance = Eigen::Matrix<double, kTrackMeasurementDim, kTrackMeasurementDim>;

// Offsets of the blocks of TrackVector.
inline constexpr int kTrackP = 0;
inline constexpr int kTrackV = 3;
inline constexpr int kTrackS = 6;

enum class TrackStatus : unsigned char {
  Tentative = 0,  // born recently, not yet M-of-N confirmed; never handed to the MPC
  Confirmed,      // confirmed and matched in the latest frame
  Coasting,       // confirmed but unmatched (or not yet re-acquired): predicted, Σ growing
};

enum class MotionLabel : unsigned char {
  Static = 0,  // horizontal speed below the hysteresis band
  Dynamic,
};

const char* to_string(TrackStatus status);
const char* to_string(MotionLabel label);

struct Track {
  int id = -1;                        // unique while the tracker lives, increasing with birth
  TrackStatus status = TrackStatus::Tentative;
  MotionLabel motion = MotionLabel::Static;
  double t_s = 0.0;                   // time of x and P (the latest frame)
  TrackVector x = TrackVector::Zero();          // [p_w, v_w, (l, w, h)]
  TrackCovariance P = TrackCovariance::Identity();
  double yaw_w = 0.0;                 // yaw of the last matched box (faces the camera)
  double born_t_s = 0.0;
  double last_matched_t_s = 0.0;      // the latest frame with a matched detection
  double unmatched_s = 0.0;           // time unmatched since last (re-)acquired
  double unmatched_in_fov_s = 0.0;    // ... of which predicted inside FOV+range, not occluded
  std::uint32_t hit_history = 0;      // bit 0: the latest frame matched; bit k: k frames ago
  int hits = 0;                       // frames matched since birth
  int frames = 0;                     // frames processed since birth (birth frame included)
  int consecutive_misses = 0;
  int consecutive_hits = 0;
  double last_d2 = 0.0;               // Mahalanobis distance² of the latest match
  // Manoeuvre detector (manoeuvre.hpp): the averaged horizontal normalised innovation and
  // whether the track is predicted with the manoeuvre process noise.
  double nis_xy_avg = 0.0;
  bool manoeuvring = false;
  // The coasting state before the first match of a re-acquisition attempt: restored when the
  // attempt fails (a miss before reacquire_hits matches), so that stray clutter in a coasting
  // track's wide gate does not drag it away.
  TrackVector trial_x = TrackVector::Zero();
  TrackCovariance trial_P = TrackCovariance::Zero();
  double trial_t_s = 0.0;

  Vec3 p_w() const { return x.segment<3>(kTrackP); }
  Vec3 v_w() const { return x.segment<3>(kTrackV); }
  Vec3 size() const { return x.segment<3>(kTrackS); }
  Mat3 sigma_p_w() const { return P.block<3, 3>(kTrackP, kTrackP); }
  Mat3 sigma_v_w() const { return P.block<3, 3>(kTrackV, kTrackV); }
  Mat3 sigma_s() const { return P.block<3, 3>(kTrackS, kTrackS); }
  bool confirmed() const { return status != TrackStatus::Tentative; }
};

// A track the static map holds (core/dodge/map): confirmed, labelled Static and that for at least
// min_age_s since birth. A walker is born Static (v = 0) and needs a few frames to show its speed,
// so a young static track stays with the moving obstacles instead of printing its path into the map.
inline bool settled_static(const Track& t, double min_age_s) {
  return t.confirmed() && t.motion == MotionLabel::Static && t.t_s - t.born_t_s >= min_age_s;
}

using TrackList = FixedVector<Track, kMaxTracks>;

}  // namespace dodge
