#include "dodge/harness/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "dodge/harness/run_logs.hpp"
#include "dodge/harness/sim_scene.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/port/depth_sequence.hpp"
#include "dodge/world/estimator.hpp"
#include "dodge/world/plant.hpp"
#include "dodge/world/random.hpp"
#include "dodge/world/world.hpp"
#include "sim/depth_renderer.hpp"

namespace fs = std::filesystem;

namespace dodge::harness {
namespace {

// Independent random streams of one run.
enum Stream : std::uint64_t { kGustStream = 0, kEstimatorStream = 1, kRenderStream = 2 };

// CPU seconds the calling thread has run (what a run costs, whatever else shares the core).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double micros_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
}

StateVector initial_state(const world::Scenario& s) {
  StateVector x = StateVector::Zero();
  x.segment<3>(kPx) = s.mav.start;
  x[kPsi] = s.mav.start_yaw_rad;
  return x;
}

PoseEstimate true_pose(double t_s, const StateVector& x) {
  PoseEstimate p;
  p.t_s = t_s;
  p.p_w = x.segment<3>(kPx);
  p.q_wb = quaternion_from_euler(EulerZyx{x[kPhi], x[kTheta], x[kPsi]});
  return p;
}

std::string mpc_outcome(Status status, const plan::MpcInfo& info) {
  if (info.fallback) return "fallback";
  return to_string(status);
}

}  // namespace

PipelineParams pipeline_params_for(const world::Scenario& s, const PipelineParams& base,
                                   WorkspaceKnowledge workspace) {
  PipelineParams p = base;
  p.camera.set_intrinsics(CameraIntrinsics{s.sensor.fx, s.sensor.fy, s.sensor.cx, s.sensor.cy});
  p.camera.width = s.sensor.width;
  p.camera.height = s.sensor.height;
  p.mpc.limits.max_vxy_mps = s.mav.max_speed_mps;
  p.mpc.mav_radius_m = s.mav.radius_m;
  constexpr double kFloorClearanceM = 0.3;
  plan::WorkspaceBox& box = p.mpc.workspace;
  if (workspace == WorkspaceKnowledge::KnownRoom) {
    // The MAV's centre keeps its radius from the walls and the ceiling.
    const Vec3 margin(s.mav.radius_m, s.mav.radius_m, 0.0);
    box.min_w = s.bounds_min + margin;
    box.max_w = s.bounds_max - margin;
  } else {
    box.min_w = plan::WorkspaceBox{}.min_w;
    box.max_w = plan::WorkspaceBox{}.max_w;
    box.min_w.z() = s.bounds_min.z();
    box.max_w.z() = s.bounds_max.z();
  }
  box.min_w.z() += kFloorClearanceM;
  box.max_w.z() -= s.mav.radius_m;
  if (s.geofence.enabled) {
    box.min_w = box.min_w.cwiseMax(s.geofence.min_w);
    box.max_w = box.max_w.cwiseMin(s.geofence.max_w);
  }
  return p;
}

RunResult run_closed_loop(const world::Scenario& scenario, const PipelineParams& params,
                          std::uint64_t seed, const RunOptions& options, RunTiming* timing) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_s();
  const world::World world(scenario);
  SimScene scene(world);
  world::PlantParams plant_params;
  plant_params.gusts = scenario.disturbance;
  plant_params.limits = params.mpc.limits;
  world::Plant plant(plant_params, initial_state(scenario), world::derive_seed(seed, kGustStream));
  world::Estimator estimator(scenario.estimator, world::derive_seed(seed, kEstimatorStream));
  std::mt19937_64 render_rng(world::derive_seed(seed, kRenderStream));
  sim::DepthNoise noise;
  noise.enabled = scenario.sensor.noise;
  sim::DepthImage image(scenario.sensor.width, scenario.sensor.height);
  auto pipeline = std::make_unique<Pipeline>(params);
  if (!ok(pipeline->init_status()))
    throw std::runtime_error("pipeline parameters are invalid (" +
                             std::string(to_string(pipeline->init_status())) + ")");

  const std::string partial = options.out_dir + ".partial";
  fs::remove_all(partial);
  fs::create_directories(partial);
  RunLogs logs(partial);
  std::unique_ptr<port::DepthSequenceWriter> frames;
  if (options.save_frames) {
    port::CameraConfig camera;
    camera.width = scenario.sensor.width;
    camera.height = scenario.sensor.height;
    camera.intrinsics = params.camera.intrinsics();
    camera.rate_hz = scenario.sensor.rate_hz;
    frames = std::make_unique<port::DepthSequenceWriter>((fs::path(partial) / "frames").string(), camera);
  }

  RunResult result;
  result.seed = seed;
  RunMonitor monitor(world, result);
  Goal goal;
  goal.p_w = scenario.mav.goal;
  std::vector<TrackSample> track_samples;
  std::vector<world::ObstacleState> obstacles;

  const double frame_period = 1.0 / scenario.sensor.rate_hz;
  long next_frame = 0, next_control = 0, frame_count = 0;
  result.end_reason = "timeout";
  double nearest_m = monitor.on_plant_step(0.0, scenario.mav.start, Vec3::Zero());
  while (true) {
    const double t = plant.time();
    const StateVector& x = plant.state();
    // Frames first: at t = 0 the MPC needs the first frame.
    if (t + 1e-9 >= next_frame * frame_period) {
      ++next_frame;
      const world::Estimate est = estimator.estimate(t, x);
      scene.update(t);
      sim::render(scene.scene(), params.camera.intrinsics(), true_pose(t, x), noise, render_rng, image);
      const DepthImageView view = image.view(t);
      const auto start = std::chrono::steady_clock::now();
      const Status depth_status = pipeline->on_depth(view, est.pose);
      const double us = micros_since(start);
      result.detect_us.push_back(us);
      logs.depth_call(t, us, depth_status, pipeline->detections().size(), pipeline->tracks().size(),
                      pipeline->info().num_static_cells);
      logs.detections(t, frame_count, pipeline->detections());
      logs.tracks(t, frame_count, pipeline->tracks());
      logs.static_map(t, frame_count, pipeline->static_map());
      track_samples.clear();
      for (const Track& tr : pipeline->tracks())
        track_samples.push_back(TrackSample{tr.id, tr.confirmed(), tr.p_w(), tr.v_w(),
                                            tr.last_matched_t_s == tr.t_s});
      monitor.on_tracks(t, track_samples);
      world.obstacles_at(t, obstacles);
      logs.obstacles(t, obstacles, x.segment<3>(kPx));
      if (frames) frames->write_frame(view, est.pose);
      ++frame_count;
    }
    if (t + 1e-9 >= next_control * options.control_period_s) {
      ++next_control;
      const world::Estimate est = estimator.estimate(t, x);
      InputVector u = InputVector::Zero();
      const auto start = std::chrono::steady_clock::now();
      const Status status = pipeline->on_control(t, est.state, goal, &u);
      const double us = micros_since(start);
      result.mpc_us.push_back(us);
      const std::string outcome = mpc_outcome(status, pipeline->mpc_info());
      ++result.mpc_status[outcome];
      const plan::MpcInfo& mpc = pipeline->mpc_info();
      if (mpc.relaxed_state_rows > 0) ++result.relaxed_state_row_steps;
      if (mpc.relaxed_to_free_response) ++result.free_response_relaxation_steps;
      result.static_usage.add(mpc);
      plant.set_command(u);
      logs.control_call(t, us, outcome, mpc, pipeline->info().waypoint_w);
      logs.plan(t, outcome, pipeline->plan());
    }
    // The trajectory log at 100 Hz; the separation is checked at every step.
    if (plant.counters().steps % 10 == 0)
      logs.trajectory(t, x, plant.applied_command(), nearest_m);
    plant.step();
    const double t1 = plant.time();
    const Vec3 p = plant.state().segment<3>(kPx), v = plant.state().segment<3>(kVx);
    nearest_m = monitor.on_plant_step(t1, p, v);
    if (monitor.check_goal(t1, p)) {
      result.end_reason = "goal";
      break;
    }
    if (world.wall_clearance(p) < 0.0) {
      result.end_reason = "left_workspace";
      break;
    }
    if (t1 >= scenario.duration_s) break;
  }
  result.end_time_s = plant.time();
  result.saturated_commands = plant.counters().saturated_commands;
  result.rejected_commands = plant.counters().rejected_commands;
  if (frames) frames->finish();
  logs.commit(pipeline->static_map());
  fs::remove_all(options.out_dir);
  fs::rename(partial, options.out_dir);
  if (timing) {
    timing->sim_s = result.end_time_s;
    timing->wall_s = micros_since(wall_start) * 1e-6;
    timing->cpu_s = thread_cpu_s() - cpu_start;
  }
  return result;
}

}  // namespace dodge::harness
