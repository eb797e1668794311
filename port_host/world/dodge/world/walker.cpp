#include "dodge/world/walker.hpp"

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
  const std::size_t n = spec_.waypoints.size();
  const std::size_t segments = spec_.loop && n > 1 ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    cumulative_m_.push_back(path_length_m_);
    path_length_m_ += (spec_.waypoints[(i + 1) % n] - spec_.waypoints[i]).norm();
  }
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
  if (t_s <= spec_.start_delay_s || path_length_m_ <= 0.0) return s;

  double travelled = spec_.speed_mps * (t_s - spec_.start_delay_s);
  if (spec_.loop) {
    travelled = std::fmod(travelled, path_length_m_);
  } else if (travelled >= path_length_m_) {
    const Vec3 d = w[n - 1] - w[n - 2];
    s.center = w.back();
    s.yaw_rad = std::atan2(d.y(), d.x());
    return s;  // arrived: standing at the last waypoint
  }
  // Segment holding `travelled` (few segments: a linear scan is clearer than a search).
  std::size_t i = 0;
  while (i + 1 < cumulative_m_.size() && cumulative_m_[i + 1] <= travelled) ++i;
  const Vec3 a = w[i], b = w[(i + 1) % n];
  const double length = (b - a).norm();
  if (length <= 0.0) return s;
  const Vec3 dir = (b - a) / length;
  s.center = a + dir * (travelled - cumulative_m_[i]);
  s.velocity = dir * spec_.speed_mps;
  s.yaw_rad = std::atan2(dir.y(), dir.x());
  return s;
}

}  // namespace dodge::world
