#pragma once
// One closed-loop run of a scenario: the world and its walkers, the renderer as the D435
// (60 Hz, from the true pose), the estimator (truth + noise, with its covariance) feeding the
// pipeline, on_control every 60 ms, commands held by the 1 kHz plant until the next one. Stops
// at the goal, at the scenario's duration, or when the MAV leaves the workspace.
#include <cstdint>
#include <string>

#include "dodge/harness/run_metrics.hpp"
#include "dodge/pipeline/pipeline.hpp"
#include "dodge/world/scenario.hpp"

namespace dodge::harness {

struct RunOptions {
  std::string out_dir;       // the run's logs go to out_dir (written as out_dir.partial first)
  bool save_frames = false;  // depth PNGs and poses.csv in the replay layout, in out_dir/frames
  double control_period_s = 0.06;
};

struct RunTiming {
  double sim_s = 0.0;   // simulated time
  double wall_s = 0.0;  // CPU wall time the run took
  double cpu_s = 0.0;   // CPU time of the run's thread: its cost, also on a loaded machine
};

// What the planner is told of the room (mpc.workspace).
enum class WorkspaceKnowledge {
  // What a pilot sets on a real flight: the floor clearance (the MAV's centre 0.3 m above the
  // floor), the maximum altitude (ceiling - radius) and the scenario's geofence if it has one;
  // walls, partitions and furniture must be seen to be avoided.
  FlightEnvelope,
  // The room's six faces, shrunk by the MAV's radius (0.3 m off the floor): walls for free, the
  // comparison (dodge-sim --known-workspace) and the golden recording.
  KnownRoom,
};

// The pipeline parameters for a scenario: its camera, its speed limit and mpc.workspace.
PipelineParams pipeline_params_for(const world::Scenario& scenario, const PipelineParams& base,
                                   WorkspaceKnowledge workspace = WorkspaceKnowledge::FlightEnvelope);

// Runs one seed. Throws std::runtime_error for I/O failures; a failing pipeline call is part
// of the result (mpc_status, end_reason), not an exception.
RunResult run_closed_loop(const world::Scenario& scenario, const PipelineParams& params,
                          std::uint64_t seed, const RunOptions& options, RunTiming* timing = nullptr);

}  // namespace dodge::harness
