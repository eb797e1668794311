#pragma once
// A closed loop for the MPC tests: the simulator's 1 kHz plant (dodge_world, bebop_dynamics
// integrated by its own RK4) with zero-order-hold commands, the MPC every dt with the true state
// (optionally with noise on its velocity) and the true obstacle states predicted at constant velocity (no sensing), separations measured
// at every plant step.
#include <cmath>
#include <memory>
#include <vector>

#include "dodge/plan/cc_mpc.hpp"
#include "plan_test_support.hpp"

namespace dodge::test {

struct Walker {
  Vec3 p0 = Vec3::Zero();  // centre at t = 0
  Vec3 v = Vec3::Zero();
  Vec3 semi_axes = Vec3(0.35, 0.35, 1.47);  // a person: (sqrt(3)/2)(0.4, 0.4, 1.7)
  double yaw = 0.0;
  Vec3 at(double t) const { return p0 + v * t; }
};

struct ClosedLoopOptions {
  double duration_s = 14.0;
  double gust_sigma_mps2 = 0.0;
  double velocity_noise_mps = 0.0;  // white noise on the velocity the MPC gets (a VIO's error)
  std::uint64_t seed = 1;
};

struct ClosedLoopResult {
  std::vector<Vec3> positions;   // at every MPC step
  std::vector<double> times;
  std::vector<double> yaws;      // at every MPC step
  double min_separation_m = 1e9;  // MAV centre to the walker ellipsoid surfaces, at 1 kHz
  double min_separation_t_s = 0.0;
  int steps = 0;
  int fallbacks = 0;
  // How far the QP's first input, before the MPC's output clamp, lies outside the input bounds
  // (max over solved steps and components, radians or m/s; <= 0 inside). The clamp makes every
  // command look bounded, so this is what shows a QP or a condensing that breaks the bounds.
  // Measured with one SQP iteration (params.max_sqp_iterations == 1) only; else -inf.
  double max_unclamped_input_excess = -INFINITY;
  int fov_violations_beyond_slack = 0;  // plan outside the FOV by more than its slack + 1 mm
  double max_fov_slack = 0.0;
  double max_obstacle_slack = 0.0;
  int max_qp_iterations = 0;
  double max_horizontal_speed_mps = 0.0;  // true |(vx, vy)|, at 1 kHz
  int relaxed_to_free_response = 0;       // steps whose state rows fell back to the free response
  Vec3 final_position = Vec3::Zero();
};

ClosedLoopResult run_closed_loop(const plan::MpcParams& params, const StateVector& x0,
                                 const Goal& goal, const std::vector<Walker>& walkers,
                                 const ClosedLoopOptions& options = ClosedLoopOptions{});

}  // namespace dodge::test
