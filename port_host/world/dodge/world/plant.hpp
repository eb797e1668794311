#pragma once
// The simulator's plant: the Bebop 2 model of docs/design.md "Bebop model" (bebop_dynamics, the shared equations)
// integrated with its own classical RK4 at a fixed 1 kHz, with random gusts and zero-order-hold
// commands. It deliberately shares nothing with the MPC's discretisation but the equations, so
// the closed loop tests the MPC against a plant it did not build itself.
#include <cstdint>
#include <random>

#include "dodge/plan/bebop_model.hpp"
#include "dodge/types.hpp"

namespace dodge::world {

// Gusts: a first-order Gauss-Markov (Ornstein-Uhlenbeck) acceleration added to v' in the world
// frame, per axis. sigma is the stationary standard deviation; tau its correlation time.
struct GustParams {
  Vec3 accel_sigma_mps2 = Vec3(0.3, 0.3, 0.1);
  double correlation_time_s = 0.5;
};

struct PlantParams {
  BebopModelParams model;
  BebopLimits limits;   // the vehicle's own command saturation (the Bebop's firmware limits)
  GustParams gusts;
  double rate_hz = 1000.0;
};

// What happened to the last command handed to set_command().
enum class CommandResult : unsigned char {
  Applied,    // within limits, applied as given
  Saturated,  // some component beyond its limit: applied saturated, as the vehicle would
  Rejected,   // non-finite: ignored, the previous command is held
};

struct PlantCounters {
  std::uint64_t steps = 0;
  std::uint64_t commands = 0;
  std::uint64_t saturated_commands = 0;
  std::uint64_t rejected_commands = 0;
};

class Plant {
 public:
  Plant(const PlantParams& params, const StateVector& x0, std::uint64_t seed);

  // Zero-order hold: the command acts from the next step until the next set_command().
  CommandResult set_command(const InputVector& u);

  // One fixed step of 1/rate_hz seconds (RK4; the gust is held over the step).
  void step();
  // Steps until time() has reached t_s (no step if it already has).
  void advance_to(double t_s);

  double time() const { return static_cast<double>(counters_.steps) * dt_s_; }
  double dt() const { return dt_s_; }
  const StateVector& state() const { return x_; }
  const InputVector& applied_command() const { return u_; }
  const Vec3& gust_accel() const { return gust_; }
  const PlantCounters& counters() const { return counters_; }
  const PlantParams& params() const { return params_; }

 private:
  StateVector derivative(const StateVector& x) const;

  PlantParams params_;
  double dt_s_;
  StateVector x_;
  InputVector u_ = InputVector::Zero();
  Vec3 gust_ = Vec3::Zero();
  PlantCounters counters_;
  std::mt19937_64 rng_;
};

}  // namespace dodge::world
