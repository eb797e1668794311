#include "dodge/track/lifecycle.hpp"

#include <cmath>

namespace dodge {

int recent_hits(std::uint32_t history, int window) {
  const std::uint32_t mask = window >= 32 ? 0xFFFFFFFFu : ((1u << window) - 1u);
  std::uint32_t bits = history & mask;
  int count = 0;
  while (bits != 0u) {  // at most 32 iterations
    bits &= bits - 1u;
    ++count;
  }
  return count;
}

void lifecycle_birth(int id, double t_s, double yaw_w, Track& t) {
  t.id = id;
  t.status = TrackStatus::Tentative;
  t.motion = MotionLabel::Static;  // v = 0 at birth
  t.t_s = t_s;
  t.yaw_w = yaw_w;
  t.born_t_s = t_s;
  t.last_matched_t_s = t_s;
  t.unmatched_s = 0.0;
  t.unmatched_in_fov_s = 0.0;
  t.hit_history = 1u;
  t.hits = 1;
  t.frames = 1;
  t.consecutive_misses = 0;
  t.consecutive_hits = 1;
  t.last_d2 = 0.0;
}

void lifecycle_frame(bool matched, bool predicted_in_view, double t_s, double dt_s,
                     const TrackerParams& params, Track& t) {
  t.hit_history = (t.hit_history << 1) | (matched ? 1u : 0u);
  ++t.frames;
  if (matched) {
    ++t.hits;
    ++t.consecutive_hits;
    t.consecutive_misses = 0;
    t.last_matched_t_s = t_s;
    if (t.status == TrackStatus::Coasting) {
      // Not yet re-acquired: the coast timers are held, neither reset nor advanced.
      if (t.consecutive_hits < params.reacquire_hits) return;
      t.status = TrackStatus::Confirmed;
    }
    t.unmatched_s = 0.0;
    t.unmatched_in_fov_s = 0.0;
    if (t.status == TrackStatus::Tentative &&
        recent_hits(t.hit_history, params.confirm_window) >= params.confirm_hits)
      t.status = TrackStatus::Confirmed;
    return;
  }
  ++t.consecutive_misses;
  t.consecutive_hits = 0;
  t.unmatched_s += dt_s;
  if (predicted_in_view) t.unmatched_in_fov_s += dt_s;
  if (t.status == TrackStatus::Confirmed) t.status = TrackStatus::Coasting;
}

bool lifecycle_expired(const Track& t, const TrackerParams& params) {
  if (t.status == TrackStatus::Tentative) {
    // It can no longer gather M hits in a window of N, or it lingers unconfirmed.
    if (t.consecutive_misses > params.confirm_window - params.confirm_hits) return true;
    return t.frames > 3 * params.confirm_window;
  }
  if (t.unmatched_s > params.max_coast_s) return true;
  return t.unmatched_in_fov_s > params.max_coast_in_fov_s;
}

void update_motion_label(const TrackerParams& params, Track& t) {
  const double speed = std::hypot(t.x(kTrackV + 0), t.x(kTrackV + 1));
  if (t.motion == MotionLabel::Static && speed > params.dynamic_speed_on_mps)
    t.motion = MotionLabel::Dynamic;
  else if (t.motion == MotionLabel::Dynamic && speed < params.dynamic_speed_off_mps)
    t.motion = MotionLabel::Static;
}

}  // namespace dodge
