#pragma once
// Commands for when the MPC cannot produce a plan: the last plan's input for this time while it
// lasts, else a braking law that brings the MAV to hover; and the saturation to the input bounds
// that every command the MPC outputs passes through (clamp_command()).
#include "dodge/plan/bebop_model.hpp"
#include "dodge/plan/mpc_plan.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

enum class FallbackKind : unsigned char {
  None = 0,     // the command is u0 of the plan this step solved
  ShiftedPlan,  // the previous plan's input for this time
  Brake,        // no plan left: braking toward hover
};
const char* to_string(FallbackKind kind);

struct FallbackCommand {
  InputVector u = InputVector::Zero();  // within the bounds
  FallbackKind kind = FallbackKind::Brake;
};
// plan: the last plan, nullptr when there is none; plan_age: steps since it was computed (its
// input u[plan_age] is this step's while plan_age < plan->num_stages). x: the state, nullptr when
// it is not valid (then the braking command is zero: level, hold altitude).
FallbackCommand fallback_command(const MpcPlan* plan, int plan_age, const StateVector* x,
                                 const BebopLimits& limits);

// Each component clamped to its bound; a non-finite component becomes 0 (level, hold altitude,
// no yaw rate), so the result is always finite and within bounds.
InputVector clamp_command(const InputVector& u, const BebopLimits& limits);

// Brakes the horizontal velocity with the tilt (in the yaw frame: v' = g tan(theta) forward,
// -g tan(phi) left), holds altitude and yaw. Non-finite state components count as zero.
InputVector braking_command(const StateVector& x, const BebopLimits& limits);

}  // namespace dodge::plan
