#pragma once
// static_map.csv of dodge-sim and dodge-replay: the static map's reported cells (StaticMap::
// reported) as snapshots, one every snapshot_period_s of frame time from the first frame and
// one of the last frame, so that a 25 s run at 60 Hz writes ~26 maps, not 1500. Columns:
// frame, t_s, ix, iy, x_min_m, y_min_m, x_max_m, y_max_m, z_min_m, z_max_m, slabs, hits,
// last_seen_t_s (a cell's square in W, its z range, its occupied slabs as a bit mask, its hits
// and when it was last seen occupied).
// A snapshot of an empty map writes no row. The file appears only on commit().
//
// static_boxes.csv (dodge-replay --goal): per MPC step the boxes handed to the MPC
// (Pipeline::static_boxes): t_s, id, x_min_m, y_min_m, z_min_m, x_max_m, y_max_m, z_max_m.
#include <string>

#include "dodge/map/static_map.hpp"
#include "dodge/port/csv_writer.hpp"
#include "dodge/static_obstacle.hpp"

namespace dodge::harness {

class StaticMapLog {
 public:
  explicit StaticMapLog(const std::string& dir, double snapshot_period_s = 1.0);

  // After each on_depth: a snapshot when snapshot_period_s has passed since the last one.
  void frame(double t_s, long frame, const StaticMap& map);
  // The last frame's map (the map as it is now) unless frame() just wrote it; then commit.
  void finish(const StaticMap& map);

  long snapshots() const { return snapshots_; }

 private:
  void write(double t_s, long frame, const StaticMap& map);

  port::CsvWriter cells_;
  double period_s_;
  bool has_snapshot_ = false;
  double last_snapshot_t_s_ = 0.0;
  bool has_frame_ = false;
  double last_t_s_ = 0.0;
  long last_frame_ = 0;
  bool last_written_ = false;
  long snapshots_ = 0;
};

class StaticBoxLog {
 public:
  explicit StaticBoxLog(const std::string& dir);
  void step(double t_s, const StaticBoxList& boxes);
  void commit() { boxes_.commit(); }

 private:
  port::CsvWriter boxes_;
};

}  // namespace dodge::harness
