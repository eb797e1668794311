#pragma once
// The batch summary of dodge-sim (summary.json and the printed table) over the runs' results.
#include <map>
#include <string>
#include <vector>

#include "dodge/harness/run_metrics.hpp"

namespace dodge::harness {

struct Percentiles {
  double p50 = 0.0, p75 = 0.0, p99 = 0.0, max = 0.0;
  std::size_t count = 0;
};

// Linear interpolation between order statistics (numpy's default); all zero for no values.
double percentile(std::vector<double> values, double q);
Percentiles percentiles(const std::vector<double>& values);

// One run as summary.json lists it.
struct RunLine {
  std::uint64_t seed = 0;
  bool collision = false;
  bool goal_reached = false;
  std::string end_reason;
  double min_separation_m = 0.0;
  double min_separation_time_s = 0.0;
  std::string min_separation_to;          // RunResult::min_separation_to
  double min_obstacle_separation_m = 0.0;
  std::vector<std::string> collided_with;
};

struct Summary {
  std::string scenario;
  double mav_radius_m = 0.4;     // the collision threshold of the separation
  // Set by the caller: whether the planner was given the room's walls (WorkspaceKnowledge::
  // KnownRoom), the room box and the scenario's geofence (for the report's top view).
  bool known_workspace = false;
  Vec3 room_min_w = Vec3::Zero(), room_max_w = Vec3::Zero();
  bool has_geofence = false;
  Vec3 geofence_min_w = Vec3::Zero(), geofence_max_w = Vec3::Zero();
  int runs = 0;
  int collisions = 0;             // runs whose separation fell below the MAV radius
  int goal_reached = 0;           // runs
  double min_separation_m = 0.0;  // over all runs and plant steps, to obstacles and walls
  double min_obstacle_separation_m = 0.0;  // the same to obstacles only
  double separation_p5_m = 0.0;   // of the nearest-surface separation samples of all runs
  int wall_collisions = 0;        // runs that touched a side wall
  double mean_time_to_goal_s = 0.0;  // over runs that reached the goal (NaN if none did)
  double max_speed_mps = 0.0;
  // Share of plant steps over 1.05 x the horizontal speed limit (RunResult::over_speed_limit_steps).
  double over_speed_limit_fraction = 0.0;
  // Confirmed tracks near a walker and updated by a detection in that frame (NaN without any).
  double track_pos_rmse_m = 0.0;
  double track_vel_rmse_mps = 0.0;
  std::size_t track_samples = 0;
  // The same for confirmed tracks coasting on prediction in that frame (not updated).
  double coast_pos_rmse_m = 0.0;
  double coast_vel_rmse_mps = 0.0;
  std::size_t coast_samples = 0;
  double false_tracks_per_min = 0.0;
  Percentiles detect_ms, mpc_ms;  // detect_ms: on_depth, detection and tracking together
  std::map<std::string, int> mpc_status;
  // Control steps that widened violated state rows, and those widened to the free response
  // (RunResult::relaxed_state_row_steps, free_response_relaxation_steps).
  int relaxed_state_row_steps = 0;
  int free_response_relaxation_steps = 0;
  // The MPC's use of the static map's boxes over all runs' control steps.
  StaticUsage static_usage;
  double min_wall_clearance_m = 0.0;
  double real_time_factor = 0.0;  // simulated / wall seconds per run on one core (set by the caller)
  std::vector<std::string> failed_runs;  // "seed: reason" for runs with a collision or no goal
  std::vector<RunLine> run_lines;        // every run, in the order given
};

Summary summarise(const std::string& scenario, const std::vector<RunResult>& runs);
// Atomic write of summary.json.
void write_summary_json(const std::string& path, const Summary& s);
// The human-readable table printed at the end of a batch.
std::string format_summary_table(const Summary& s);

}  // namespace dodge::harness
