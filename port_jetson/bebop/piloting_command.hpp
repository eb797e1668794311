#pragma once
// The MPC's u = [phi_c theta_c vz_c psi_rate_c] as a Bebop PCMD (BEBOP_PROTOCOL.md section 4).
// PilotingCommand is the only type the link accepts for PCMD, and it can only be made by the
// factories below, which round and clip every field to [-100, 100] and turn anything
// non-finite into hover: an out-of-bound command cannot be built, so it cannot be sent.
#include "commands.hpp"
#include "dodge/types.hpp"

namespace dodge::bebop {

// The drone's current piloting settings, in the drone's units.
struct DroneLimits {
  double max_tilt_deg = 12.0;
  double max_vertical_speed_mps = 1.0;
  double max_rotation_speed_deg_s = 90.0;
};
bool valid(const DroneLimits& limits);

class PilotingCommand {
 public:
  // flag 0, all zero: the drone holds its position itself.
  static PilotingCommand hover() { return PilotingCommand(); }
  // roll% = 100 phi_c / MaxTilt, pitch% = 100 theta_c / MaxTilt, gaz% = 100 vz_c / MaxVz,
  // yaw% = -100 psi_rate_c / MaxRot (psi_rate > 0 is counter-clockwise; +yaw% is clockwise).
  // Hover when u or limits are not finite or the limits are not positive.
  static PilotingCommand from_input(const InputVector& u, const DroneLimits& limits);

  const PcmdArgs& args() const { return args_; }
  bool is_hover() const { return args_.flag == 0 && args_.roll == 0 && args_.pitch == 0 &&
                                 args_.yaw == 0 && args_.gaz == 0; }

 private:
  PilotingCommand() = default;
  PcmdArgs args_{};
};

// round(100 * value / limit) clipped to [-100, 100]; 0 for non-finite input.
std::int8_t to_percent(double value, double limit);

}  // namespace dodge::bebop
