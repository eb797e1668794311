#include "dodge/plan/fallback.hpp"

#include <cmath>

namespace dodge::plan {

namespace {
double clamp_finite(double v, double limit) {
  if (!std::isfinite(v)) return 0.0;
  return std::fmax(-limit, std::fmin(limit, v));
}
double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }
// Tilt per m/s of velocity to cancel: a ~1 s braking time constant at the Bebop's drag.
constexpr double kBrakeGainRadPerMps = 0.25;
}  // namespace

const char* to_string(FallbackKind kind) {
  switch (kind) {
    case FallbackKind::None: return "none";
    case FallbackKind::ShiftedPlan: return "shifted_plan";
    case FallbackKind::Brake: return "brake";
  }
  return "unknown";
}

FallbackCommand fallback_command(const MpcPlan* plan, int plan_age, const StateVector* x,
                                 const BebopLimits& limits) {
  FallbackCommand out;
  InputVector u;
  if (plan && plan_age < plan->num_stages) {
    u = plan->u[plan_age];
    out.kind = FallbackKind::ShiftedPlan;
  } else {
    u = x ? braking_command(*x, limits) : InputVector::Zero();
    out.kind = FallbackKind::Brake;
  }
  out.u = clamp_command(u, limits);
  return out;
}

InputVector clamp_command(const InputVector& u, const BebopLimits& limits) {
  return InputVector(clamp_finite(u[kPhiCmd], limits.max_tilt_rad),
                     clamp_finite(u[kThetaCmd], limits.max_tilt_rad),
                     clamp_finite(u[kVzCmd], limits.max_vz_cmd_mps),
                     clamp_finite(u[kPsiRateCmd], limits.max_yaw_rate_rad_s));
}

InputVector braking_command(const StateVector& x, const BebopLimits& limits) {
  const double psi = finite_or_zero(x[kPsi]);
  const double vx = finite_or_zero(x[kVx]), vy = finite_or_zero(x[kVy]);
  const double c = std::cos(psi), s = std::sin(psi);
  const double v_forward = c * vx + s * vy;
  const double v_left = -s * vx + c * vy;
  InputVector u;
  u[kThetaCmd] = -kBrakeGainRadPerMps * v_forward;  // nose up slows a forward motion
  u[kPhiCmd] = kBrakeGainRadPerMps * v_left;        // right side down slows a leftward motion
  u[kVzCmd] = 0.0;
  u[kPsiRateCmd] = 0.0;
  return clamp_command(u, limits);
}

}  // namespace dodge::plan
