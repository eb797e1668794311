#pragma once
// Commands for when the MPC cannot produce a plan: saturation to the input bounds and a braking
// law that brings the MAV to hover. Every command the MPC outputs passes through clamp_command().
#include "dodge/plan/bebop_model.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

// Each component clamped to its bound; a non-finite component becomes 0 (level, hold altitude,
// no yaw rate), so the result is always finite and within bounds.
InputVector clamp_command(const InputVector& u, const BebopLimits& limits);

// Brakes the horizontal velocity with the tilt (in the yaw frame: v' = g tan(theta) forward,
// -g tan(phi) left), holds altitude and yaw. Non-finite state components count as zero.
InputVector braking_command(const StateVector& x, const BebopLimits& limits);

}  // namespace dodge::plan
