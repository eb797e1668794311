#pragma once
// The simulated state estimator standing in for the paper's VIO: truth plus Gauss-Markov noise
// of configurable size, reported with exactly that covariance, so the pipeline receives an
// estimate whose stated uncertainty is true. Position, velocity and attitude errors are
// independent per axis; with correlation_time_s > 0 they drift slowly like VIO errors instead
// of jumping at every sample (0: white noise).
#include <cstdint>
#include <random>

#include "dodge/types.hpp"

namespace dodge::world {

struct EstimatorParams {
  double sigma_p_m = 0.04;
  double sigma_v_mps = 0.05;
  double sigma_angle_deg = 0.5;
  double correlation_time_s = 0.5;
};

struct Estimate {
  PoseEstimate pose;  // body (camera) pose, for Pipeline::on_depth
  MavState state;     // full state, for Pipeline::on_control
};

class Estimator {
 public:
  // Throws std::invalid_argument for negative or non-finite sigmas.
  Estimator(const EstimatorParams& params, std::uint64_t seed);

  // The estimate of `truth` at t_s. Times must not decrease (the error process moves forward).
  Estimate estimate(double t_s, const StateVector& truth);

  const EstimatorParams& params() const { return params_; }

 private:
  void advance_error(double t_s);

  EstimatorParams params_;
  std::mt19937_64 rng_;
  StateVector error_ = StateVector::Zero();
  StateVector sigma_ = StateVector::Zero();
  double t_last_s_ = 0.0;
  bool started_ = false;
};

}  // namespace dodge::world
