#include "closed_loop.hpp"

#include <cmath>

#include "dodge/world/plant.hpp"
#include "dodge/world/random.hpp"

namespace dodge::test {


ClosedLoopResult run_closed_loop(const plan::MpcParams& params, const StateVector& x0,
                                 const Goal& goal, const std::vector<Walker>& walkers,
                                 const ClosedLoopOptions& options) {
  ClosedLoopResult out;
  auto mpc = std::make_unique<plan::CcMpc>(params);
  world::PlantParams pp;
  pp.model = params.model;
  pp.limits = params.limits;
  pp.gusts.accel_sigma_mps2 = Vec3::Constant(options.gust_sigma_mps2);
  world::Plant plant(pp, x0, options.seed);
  const int plant_steps_per_stage = static_cast<int>(std::lround(params.dt_s * pp.rate_hz));
  const int n_steps = static_cast<int>(options.duration_s / params.dt_s);
  std::mt19937_64 estimate_rng(world::derive_seed(options.seed, 7));
  for (int i = 0; i < n_steps; ++i) {
    const double t = plant.time();
    MavState state;
    state.t_s = t;
    state.x = plant.state();
    if (options.velocity_noise_mps > 0.0)
      for (int a = 0; a < 3; ++a)
        state.x[kVx + a] += options.velocity_noise_mps * world::standard_normal(estimate_rng);
    state.gamma = StateCovariance::Identity() * 1e-4;
    PredictedObstacleList obstacles;
    for (std::size_t w = 0; w < walkers.size(); ++w)
      obstacles.push_back(constant_velocity_obstacle(static_cast<int>(w), walkers[w].at(t),
                                                     walkers[w].v, walkers[w].semi_axes,
                                                     walkers[w].yaw, params.num_stages,
                                                     params.dt_s));
    const InputVector lin_u0 = next_linearization_u0(*mpc);
    InputVector u;
    mpc->step(state, goal, obstacles, &u);
    const plan::MpcInfo& info = mpc->info();
    ++out.steps;
    if (info.fallback) ++out.fallbacks;
    if (info.relaxed_to_free_response) ++out.relaxed_to_free_response;
    out.max_unclamped_input_excess =
        std::fmax(out.max_unclamped_input_excess, unclamped_input_excess(*mpc, lin_u0));
    if (!info.fallback) {
      if (params.fov.enabled && info.min_fov_margin < -info.fov_slack - 1e-3)
        ++out.fov_violations_beyond_slack;
      out.max_fov_slack = std::fmax(out.max_fov_slack, info.fov_slack);
      out.max_obstacle_slack = std::fmax(out.max_obstacle_slack, info.max_obstacle_slack);
      out.max_qp_iterations = std::max(out.max_qp_iterations, info.qp_iterations);
    }
    out.positions.push_back(state.x.segment<3>(kPx));
    out.times.push_back(t);
    out.yaws.push_back(state.x[kPsi]);
    plant.set_command(u);
    for (int s = 0; s < plant_steps_per_stage; ++s) {
      plant.step();
      const Vec3 p = plant.state().segment<3>(kPx);
      out.max_horizontal_speed_mps = std::fmax(
          out.max_horizontal_speed_mps, std::hypot(plant.state()[kVx], plant.state()[kVy]));
      for (const Walker& w : walkers) {
        const double d = distance_to_ellipsoid_surface(p, w.at(plant.time()), w.semi_axes, w.yaw);
        if (d < out.min_separation_m) {
          out.min_separation_m = d;
          out.min_separation_t_s = plant.time();
        }
      }
    }
  }
  out.final_position = plant.state().segment<3>(kPx);
  return out;
}

}  // namespace dodge::test
