#pragma once
// The per-run CSV logs of dodge-sim (columns documented in harness/README.md): trajectory.csv,
// obstacles_truth.csv, detections.csv, tracks.csv, plans.csv, timing.csv, static_map.csv
// (static_map_log.hpp). Each file appears only on commit(). detections.csv, tracks.csv and
// static_map.csv have the same columns as dodge-replay's.
#include <string>
#include <vector>

#include "dodge/detect/detection.hpp"
#include "dodge/harness/static_map_log.hpp"
#include "dodge/plan/cc_mpc.hpp"
#include "dodge/port/csv_writer.hpp"
#include "dodge/status.hpp"
#include "dodge/track/track.hpp"
#include "dodge/world/world.hpp"

namespace dodge::harness {

// detections.csv and tracks.csv, shared by the simulator and the replay.
class PerceptionLogs {
 public:
  explicit PerceptionLogs(const std::string& dir);
  void detections(double t_s, long frame, const DetectionList& detections);
  void tracks(double t_s, long frame, const TrackList& tracks);
  void commit();

 private:
  port::CsvWriter detections_;
  port::CsvWriter tracks_;
};

class RunLogs {
 public:
  explicit RunLogs(const std::string& dir);

  void trajectory(double t_s, const StateVector& x, const InputVector& u, double nearest_m);
  void obstacles(double t_s, const std::vector<world::ObstacleState>& obstacles, const Vec3& mav_p_w);
  void detections(double t_s, long frame, const DetectionList& d) { perception_.detections(t_s, frame, d); }
  void tracks(double t_s, long frame, const TrackList& t) { perception_.tracks(t_s, frame, t); }
  // static_cells: the map's reported cells after the frame (PipelineInfo::num_static_cells).
  void depth_call(double t_s, double us, Status status, int detections, int tracks,
                  int static_cells);
  void static_map(double t_s, long frame, const StaticMap& map) { static_map_.frame(t_s, frame, map); }
  // waypoint_w: the goal the MPC was given (the route's waypoint, else the goal).
  void control_call(double t_s, double us, const std::string& outcome, const plan::MpcInfo& info,
                    const Vec3& waypoint_w);
  void plan(double t_s, const std::string& outcome, const plan::MpcPlan& plan);
  // Writes the last frame's static map too (StaticMapLog::finish).
  void commit(const StaticMap& final_map);

 private:
  port::CsvWriter trajectory_;
  port::CsvWriter obstacles_;
  PerceptionLogs perception_;
  port::CsvWriter plans_;
  port::CsvWriter timing_;
  StaticMapLog static_map_;
};

}  // namespace dodge::harness
