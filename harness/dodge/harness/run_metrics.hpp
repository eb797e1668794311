#pragma once
// What one closed-loop run measured, built up step by step while it runs: the paper's
// separation (MAV centre to obstacle surface) at every plant step, goal arrival, speed, the
// tracking error against the truth and the per-call runtimes. summary.hpp aggregates runs.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/types.hpp"
#include "dodge/world/world.hpp"

namespace dodge::harness {

// A track as the scorer needs it (from the tracker, or read back from tracks.csv).
struct TrackSample {
  int id = 0;
  bool confirmed = false;
  Vec3 p_w = Vec3::Zero();
  Vec3 v_w = Vec3::Zero();
  // Updated by a detection in this frame (Track::last_matched_t_s is the frame time); false
  // for a track coasting on its prediction (out of view, occluded, missed).
  bool updated = true;
};

// How the MPC used the static map's boxes over control steps (MpcInfo's static fields), summed
// so that runs add up: steps whose static faces needed slack, the largest slack, the mean boxes
// and faces per step, and the smallest margin of the plan to a static face.
struct StaticUsage {
  static constexpr double kSlackUsedM = 1e-6;  // static_slack above this counts as used
  long steps = 0;
  long slack_steps = 0;       // steps with static_slack > kSlackUsedM
  double max_slack_m = 0.0;
  long boxes_sum = 0;         // num_static_boxes summed over the steps
  long faces_sum = 0;         // num_static_faces summed over the steps
  long steps_with_faces = 0;
  double min_margin_m = 0.0;  // over steps with faces (meaningless while steps_with_faces is 0)

  void add(const plan::MpcInfo& info);
  void merge(const StaticUsage& other);
  double mean_boxes() const;  // per step; 0 without steps
  double mean_faces() const;
};

struct RunResult {
  std::uint64_t seed = 0;
  bool goal_reached = false;
  double time_to_goal_s = 0.0;   // when goal_reached
  double end_time_s = 0.0;       // when the run stopped
  std::string end_reason;        // "goal", "timeout", "left_workspace", "error: ..."

  // Separation, checked at every plant step: MAV centre to the nearest surface of an obstacle
  // or a side wall. Not the floor and the ceiling: the radius is the rotors' horizontal reach
  // (the MAV is ~0.1 m tall), the flight envelope lets the centre come to 0.3 m of the floor,
  // and leaving the room box ends the run (end_reason "left_workspace").
  double min_separation_m = 1e9;        // over all obstacles, walls and steps
  double min_separation_time_s = 0.0;
  std::string min_separation_to;        // what it was to: separation_target_name()
  double min_obstacle_separation_m = 1e9;  // obstacles only (walkers and static objects)
  bool collision = false;               // separation below the MAV radius at some step
  // What the separation fell below the radius to, each once, in the order first touched.
  std::vector<std::string> collided_with;
  std::vector<double> separation_samples_m;  // nearest surface, sampled every sample_period
  double min_wall_clearance_m = 1e9;    // to any face of the room box, the floor included
  double max_speed_mps = 0.0;
  // Plant steps, and those whose horizontal speed exceeded 1.05 x the scenario's max_speed_mps:
  // the MPC's speed rows are a limit the user set, so a planner that rides over it shows here.
  std::uint64_t plant_steps = 0;
  std::uint64_t over_speed_limit_steps = 0;

  // Tracking, against the truth at each frame: confirmed tracks updated by a detection in that
  // frame (the estimator's error), and separately those coasting on prediction.
  std::vector<double> track_pos_err_m;
  std::vector<double> track_vel_err_mps;
  std::vector<double> coast_pos_err_m;
  std::vector<double> coast_vel_err_mps;
  std::set<int> false_track_ids;
  std::set<int> true_track_ids;

  // Runtimes of the pipeline's calls, microseconds.
  std::vector<double> detect_us, mpc_us;  // detect_us: on_depth (detection + tracking)
  std::map<std::string, int> mpc_status;  // ok / max_iterations / infeasible / fallback / ...
  // Control steps whose QP widened state rows the estimate already violated (MpcInfo::
  // relaxed_state_rows > 0), and those that had to widen them to the free response.
  int relaxed_state_row_steps = 0;
  int free_response_relaxation_steps = 0;
  StaticUsage static_usage;
  std::uint64_t saturated_commands = 0;
  std::uint64_t rejected_commands = 0;
};

// "walker 3" / "static 0" (the obstacle's id, as in obstacles_truth.csv: static objects first,
// in scenario order), or "wall" (a side wall).
std::string separation_target_name(const world::ObstacleState* obstacle);

// Scores one frame's tracks against the true obstacles at that time (see RunMonitor::on_tracks).
// `workspace`, when given, exempts tracks near its walls from counting as false.
struct WorkspaceBounds {
  Vec3 min_w, max_w;
};
struct TrackError {
  int track_id = 0;
  int obstacle_id = 0;
  double pos_err_m = 0.0;
  double vel_err_mps = 0.0;
  bool updated = true;  // the track's TrackSample::updated
};
void score_tracks(const std::vector<world::ObstacleState>& obstacles,
                  const std::vector<TrackSample>& tracks, double match_gate_m,
                  const WorkspaceBounds* workspace, RunResult& result,
                  std::vector<TrackError>* frame_errors = nullptr);

// Feeds a RunResult from the truth: call on_plant_step() at every plant step and
// on_tracks() at every frame. Also used on hand-made trajectories by the tests.
class RunMonitor {
 public:
  RunMonitor(const world::World& world, RunResult& result, double sample_period_s = 0.01);

  // The true MAV position and velocity at t_s. Returns the nearest obstacle's separation (walls
  // not included: trajectory.csv's nearest_separation_m).
  double on_plant_step(double t_s, const Vec3& p_w, const Vec3& v_w);
  // Tracks after the frame at t_s. A confirmed track is true when its centre is within
  // match_gate_m of an obstacle's surface (or inside it); its error is measured against the
  // nearest walker's centre and velocity (the paper's Table I: moving people), into
  // track_*_err when the track was updated in this frame, coast_*_err when it coasts; a
  // confirmed track near no obstacle and no wall of the workspace is false.
  void on_tracks(double t_s, const std::vector<TrackSample>& tracks);
  // Marks the goal reached at t_s if p_w is within the scenario's tolerance; true if reached.
  bool check_goal(double t_s, const Vec3& p_w);

  double match_gate_m = 0.5;
  static constexpr double kOverSpeedLimitRatio = 1.05;  // RunResult::over_speed_limit_steps

 private:
  const world::World& world_;
  RunResult& result_;
  double sample_period_s_;
  double next_sample_t_s_ = 0.0;
  std::vector<world::ObstacleState> obstacles_;  // scratch
};

}  // namespace dodge::harness
