#include "dodge/harness/static_map_log.hpp"

#include <filesystem>

namespace dodge::harness {
namespace {

std::string in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

StaticMapLog::StaticMapLog(const std::string& dir, double snapshot_period_s)
    : cells_(in(dir, "static_map.csv"),
             {"frame", "t_s", "ix", "iy", "x_min_m", "y_min_m", "x_max_m", "y_max_m", "z_min_m",
              "z_max_m", "slabs", "hits", "last_seen_t_s"}),
      period_s_(snapshot_period_s) {}

void StaticMapLog::frame(double t_s, long frame, const StaticMap& map) {
  has_frame_ = true;
  last_t_s_ = t_s;
  last_frame_ = frame;
  // 1e-9: frame times are multiples of 1/rate in floating point.
  last_written_ = !has_snapshot_ || t_s + 1e-9 >= last_snapshot_t_s_ + period_s_;
  if (last_written_) write(t_s, frame, map);
}

void StaticMapLog::finish(const StaticMap& map) {
  if (has_frame_ && !last_written_) write(last_t_s_, last_frame_, map);
  last_written_ = true;
  cells_.commit();
}

void StaticMapLog::write(double t_s, long frame, const StaticMap& map) {
  has_snapshot_ = true;
  last_snapshot_t_s_ = t_s;
  ++snapshots_;
  for (int slot = 0; slot < map.slot_count(); ++slot) {
    const StaticCell& cell = map.slot(slot);
    if (!map.reported(cell)) continue;
    const StaticBox box = map.box_of(cell, slot);
    cells_.row({static_cast<double>(frame), t_s, static_cast<double>(cell.ix),
                static_cast<double>(cell.iy), box.min_w.x(), box.min_w.y(), box.max_w.x(),
                box.max_w.y(), box.min_w.z(), box.max_w.z(), static_cast<double>(cell.slabs),
                static_cast<double>(cell.hits),
                cell.last_seen_t_s});
  }
}

StaticBoxLog::StaticBoxLog(const std::string& dir)
    : boxes_(in(dir, "static_boxes.csv"),
             {"t_s", "id", "x_min_m", "y_min_m", "z_min_m", "x_max_m", "y_max_m", "z_max_m"}) {}

void StaticBoxLog::step(double t_s, const StaticBoxList& boxes) {
  for (const StaticBox& b : boxes)
    boxes_.row({t_s, static_cast<double>(b.id), b.min_w.x(), b.min_w.y(), b.min_w.z(),
                b.max_w.x(), b.max_w.y(), b.max_w.z()});
}

}  // namespace dodge::harness
