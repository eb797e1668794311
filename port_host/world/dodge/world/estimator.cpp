#include "dodge/world/estimator.hpp"

#include <cmath>
#include <stdexcept>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/world/random.hpp"

namespace dodge::world {

Estimator::Estimator(const EstimatorParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {
  const double values[] = {params.sigma_p_m, params.sigma_v_mps, params.sigma_angle_deg,
                           params.correlation_time_s};
  for (double v : values)
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument("estimator: sigmas and correlation time must be finite and >= 0");
  const double sigma_angle = deg_to_rad(params.sigma_angle_deg);
  for (int i = 0; i < 3; ++i) {
    sigma_[kPx + i] = params.sigma_p_m;
    sigma_[kVx + i] = params.sigma_v_mps;
    sigma_[kPhi + i] = sigma_angle;
  }
}

void Estimator::advance_error(double t_s) {
  if (!std::isfinite(t_s)) throw std::invalid_argument("estimator: time is not finite");
  if (started_ && t_s < t_last_s_)
    throw std::invalid_argument("estimator: time went backwards");
  const double tau = params_.correlation_time_s;
  // First call: start in the stationary distribution. Same time again: same error.
  double a = 0.0;
  if (started_ && tau > 0.0) a = std::exp(-(t_s - t_last_s_) / tau);
  if (started_ && t_s == t_last_s_) return;
  const double b = std::sqrt(1.0 - a * a);
  for (int i = 0; i < kStateDim; ++i) error_[i] = a * error_[i] + b * sigma_[i] * standard_normal(rng_);
  t_last_s_ = t_s;
  started_ = true;
}

Estimate Estimator::estimate(double t_s, const StateVector& truth) {
  advance_error(t_s);
  StateVector x = truth + error_;
  x[kPsi] = wrap_to_pi(x[kPsi]);

  StateCovariance gamma = StateCovariance::Zero();
  for (int i = 0; i < kStateDim; ++i) gamma(i, i) = sigma_[i] * sigma_[i];
  // A perfect estimator still needs a positive-definite covariance at the core's boundary.
  gamma.diagonal() = gamma.diagonal().cwiseMax(1e-12);

  Estimate e;
  e.state.t_s = t_s;
  e.state.x = x;
  e.state.gamma = gamma;
  e.pose.t_s = t_s;
  e.pose.p_w = x.segment<3>(kPx);
  e.pose.q_wb = quaternion_from_euler(EulerZyx{x[kPhi], x[kTheta], x[kPsi]});
  e.pose.sigma_p_w = gamma.block<3, 3>(kPx, kPx);
  e.pose.has_gamma = true;
  e.pose.gamma = gamma;
  return e;
}

}  // namespace dodge::world
