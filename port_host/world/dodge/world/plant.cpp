#include "dodge/world/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "dodge/math/angles.hpp"
#include "dodge/world/random.hpp"

namespace dodge::world {
namespace {

double saturate(double value, double limit, bool& saturated) {
  if (value > limit) {
    saturated = true;
    return limit;
  }
  if (value < -limit) {
    saturated = true;
    return -limit;
  }
  return value;
}

}  // namespace

Plant::Plant(const PlantParams& params, const StateVector& x0, std::uint64_t seed)
    : params_(params), dt_s_(1.0 / params.rate_hz), x_(x0), rng_(seed) {
  if (!(params.rate_hz > 0.0) || !std::isfinite(params.rate_hz))
    throw std::invalid_argument("plant: rate_hz must be positive, got " +
                                std::to_string(params.rate_hz));
  if (!x0.allFinite()) throw std::invalid_argument("plant: initial state is not finite");
  if (!params.gusts.accel_sigma_mps2.allFinite() || (params.gusts.accel_sigma_mps2.array() < 0).any())
    throw std::invalid_argument("plant: gust sigma must be finite and >= 0");
  if (!std::isfinite(params.gusts.correlation_time_s))
    throw std::invalid_argument("plant: gust correlation time must be finite");
  x_[kPsi] = wrap_to_pi(x_[kPsi]);
  // Start the gust process in its stationary distribution so a run has no calm first second.
  for (int i = 0; i < 3; ++i) gust_[i] = params_.gusts.accel_sigma_mps2[i] * standard_normal(rng_);
}

CommandResult Plant::set_command(const InputVector& u) {
  ++counters_.commands;
  if (!u.allFinite()) {
    ++counters_.rejected_commands;
    return CommandResult::Rejected;
  }
  const BebopLimits& lim = params_.limits;
  bool saturated = false;
  u_[kPhiCmd] = saturate(u[kPhiCmd], lim.max_tilt_rad, saturated);
  u_[kThetaCmd] = saturate(u[kThetaCmd], lim.max_tilt_rad, saturated);
  u_[kVzCmd] = saturate(u[kVzCmd], lim.max_vz_cmd_mps, saturated);
  u_[kPsiRateCmd] = saturate(u[kPsiRateCmd], lim.max_yaw_rate_rad_s, saturated);
  if (saturated) {
    ++counters_.saturated_commands;
    return CommandResult::Saturated;
  }
  return CommandResult::Applied;
}

StateVector Plant::derivative(const StateVector& x) const {
  StateVector dx = bebop_dynamics<double>(x, u_, params_.model);
  dx.segment<3>(kVx) += gust_;
  return dx;
}

void Plant::step() {
  const double h = dt_s_;
  const StateVector k1 = derivative(x_);
  const StateVector k2 = derivative(x_ + 0.5 * h * k1);
  const StateVector k3 = derivative(x_ + 0.5 * h * k2);
  const StateVector k4 = derivative(x_ + h * k3);
  x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  x_[kPsi] = wrap_to_pi(x_[kPsi]);
  ++counters_.steps;

  // Exact discretisation of the Ornstein-Uhlenbeck gust over one step; tau <= 0 means white.
  const double tau = params_.gusts.correlation_time_s;
  const double a = tau > 0.0 ? std::exp(-h / tau) : 0.0;
  const double b = std::sqrt(1.0 - a * a);
  for (int i = 0; i < 3; ++i)
    gust_[i] = a * gust_[i] + b * params_.gusts.accel_sigma_mps2[i] * standard_normal(rng_);
}

void Plant::advance_to(double t_s) {
  // Half a step of tolerance so that floating-point round-off never adds a step.
  while (time() + 0.5 * dt_s_ < t_s) step();
}

}  // namespace dodge::world
