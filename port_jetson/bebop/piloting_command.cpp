#include "piloting_command.hpp"

#include <cmath>

namespace dodge::bebop {

bool valid(const DroneLimits& l) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  return positive(l.max_tilt_deg) && positive(l.max_vertical_speed_mps) &&
         positive(l.max_rotation_speed_deg_s);
}

std::int8_t to_percent(double value, double limit) {
  if (!std::isfinite(value) || !std::isfinite(limit) || limit <= 0.0) return 0;
  double p = std::round(100.0 * value / limit);
  if (!(p >= -100.0)) p = -100.0;  // also catches an overflow to -inf
  if (!(p <= 100.0)) p = 100.0;
  return static_cast<std::int8_t>(p);
}

PilotingCommand PilotingCommand::from_input(const InputVector& u, const DroneLimits& limits) {
  PilotingCommand c;
  if (!valid(limits) || !u.allFinite()) return c;
  constexpr double kRadToDeg = 57.295779513082320876798;
  c.args_.flag = 1;
  c.args_.roll = to_percent(u[kPhiCmd] * kRadToDeg, limits.max_tilt_deg);
  c.args_.pitch = to_percent(u[kThetaCmd] * kRadToDeg, limits.max_tilt_deg);
  c.args_.gaz = to_percent(u[kVzCmd], limits.max_vertical_speed_mps);
  c.args_.yaw = to_percent(-u[kPsiRateCmd] * kRadToDeg, limits.max_rotation_speed_deg_s);
  return c;
}

}  // namespace dodge::bebop
