#include "dodge/world/walker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace dodge::world {

Walker::Walker(WalkerSpec spec) : spec_(std::move(spec)) {
  if (spec_.waypoints.empty()) throw std::invalid_argument("walker needs at least one waypoint");
  for (const Vec3& w : spec_.waypoints)
    if (!w.allFinite()) throw std::invalid_argument("walker waypoint is not finite");
  if (!(spec_.speed_mps > 0.0) || !std::isfinite(spec_.speed_mps))
    throw std::invalid_argument("walker speed_mps must be positive");
  if (!spec_.semi_axes.allFinite() || (spec_.semi_axes.array() <= 0.0).any())
    throw std::invalid_argument("walker semi_axes must be positive");
  if (!(spec_.start_delay_s >= 0.0) || !std::isfinite(spec_.start_delay_s))
    throw std::invalid_argument("walker start_delay_s must be >= 0");
  if (!(spec_.turn_accel_mps2 >= 0.0) || !std::isfinite(spec_.turn_accel_mps2))
    throw std::invalid_argument("walker turn_accel_mps2 must be >= 0");

  const std::vector<Vec3>& w = spec_.waypoints;
  const std::size_t n = w.size();
  const std::size_t count = spec_.loop && n > 1 ? n : n - 1;
  const double v = spec_.speed_mps, a = spec_.turn_accel_mps2;
  for (std::size_t i = 0; i < count; ++i) {
    Segment seg;
    seg.start = w[i];
    const Vec3 d = w[(i + 1) % n] - w[i];
    seg.length_m = d.norm();
    seg.direction = seg.length_m > 0.0 ? Vec3(d / seg.length_m) : Vec3(Vec3::Zero());
    seg.start_time_s = path_duration_s_;
    if (a == 0.0) {
      seg.peak_speed_mps = v;
      seg.duration_s = seg.length_m / v;
    } else if (seg.length_m >= v * v / a) {
      // Trapezoid: two ramps of v/a s covering v^2/(2a) m each, cruise in between.
      seg.peak_speed_mps = v;
      seg.ramp_s = v / a;
      seg.duration_s = 2.0 * seg.ramp_s + (seg.length_m - v * v / a) / v;
    } else {
      // Triangle: half the length accelerating, half braking.
      seg.peak_speed_mps = std::sqrt(a * seg.length_m);
      seg.ramp_s = seg.peak_speed_mps / a;
      seg.duration_s = 2.0 * seg.ramp_s;
    }
    path_duration_s_ += seg.duration_s;
    segments_.push_back(seg);
  }
}

void Walker::along(const Segment& seg, double tau_s, double& distance_m,
                   double& speed_mps) const {
  const double a = spec_.turn_accel_mps2;
  const double tau = std::clamp(tau_s, 0.0, seg.duration_s);
  if (tau < seg.ramp_s) {  // speeding up from a stand
    distance_m = 0.5 * a * tau * tau;
    speed_mps = a * tau;
  } else if (tau <= seg.duration_s - seg.ramp_s) {  // cruising (all of it for instant changes)
    distance_m = 0.5 * a * seg.ramp_s * seg.ramp_s + seg.peak_speed_mps * (tau - seg.ramp_s);
    speed_mps = seg.peak_speed_mps;
  } else {  // slowing to a stand at the next waypoint
    const double left = seg.duration_s - tau;
    distance_m = seg.length_m - 0.5 * a * left * left;
    speed_mps = a * left;
  }
  distance_m = std::clamp(distance_m, 0.0, seg.length_m);
}

WalkerState Walker::state_at(double t_s) const {
  const std::vector<Vec3>& w = spec_.waypoints;
  const std::size_t n = w.size();
  WalkerState s;
  s.center = w.front();
  // The heading while standing is that of the first segment, so a standing person faces the
  // way they are about to walk.
  if (n > 1) {
    const Vec3 d = w[1] - w[0];
    s.yaw_rad = std::atan2(d.y(), d.x());
  }
  if (t_s <= spec_.start_delay_s || path_duration_s_ <= 0.0) return s;

  double t = t_s - spec_.start_delay_s;
  if (spec_.loop) {
    t = std::fmod(t, path_duration_s_);
  } else if (t >= path_duration_s_) {
    const Vec3 d = w[n - 1] - w[n - 2];
    s.center = w.back();
    s.yaw_rad = std::atan2(d.y(), d.x());
    return s;  // arrived: standing at the last waypoint
  }
  // Segment holding t (few segments: a linear scan is clearer than a search).
  std::size_t i = 0;
  while (i + 1 < segments_.size() && segments_[i + 1].start_time_s <= t) ++i;
  const Segment& seg = segments_[i];
  if (seg.length_m <= 0.0) {
    s.center = seg.start;
    return s;
  }
  double distance = 0.0, speed = 0.0;
  along(seg, t - seg.start_time_s, distance, speed);
  s.center = seg.start + seg.direction * distance;
  s.velocity = seg.direction * speed;
  s.yaw_rad = std::atan2(seg.direction.y(), seg.direction.x());
  return s;
}

}  // namespace dodge::world
