#pragma once
// Track life cycle: tentative → confirmed after M of the last N frames matched; confirmed →
// coasting when unmatched, back after reacquire_hits consecutive matches; deletion after a time
// without being (re-)acquired, sooner while predicted inside the view.
// Also the static/dynamic label, with hysteresis on the speed estimate.
#include "dodge/track/track.hpp"
#include "dodge/track/tracker_params.hpp"

namespace dodge {

// A new track born at t_s from one detection (counts as the first matched frame).
void lifecycle_birth(int id, double t_s, double yaw_w, Track& track);

// Books one processed frame at t_s, dt_s after the previous one: a hit or a miss, whether the
// (predicted) track is where the camera should see it (in view, in range, not hidden behind a
// nearer track), and the resulting status.
void lifecycle_frame(bool matched, bool predicted_in_view, double t_s, double dt_s,
                     const TrackerParams& params, Track& track);

// True when the track is to be deleted: a tentative one that cannot be confirmed any more, a
// confirmed one unmatched for longer than max_coast_s, or max_coast_in_fov_s in view.
bool lifecycle_expired(const Track& track, const TrackerParams& params);

// Static/dynamic from the horizontal speed, with the on/off hysteresis band.
void update_motion_label(const TrackerParams& params, Track& track);

// Number of matched frames among the last `window` (≤ 32).
int recent_hits(std::uint32_t hit_history, int window);

}  // namespace dodge
