#include "dodge/harness/truth_table.hpp"

#include <cmath>
#include <stdexcept>

#include "dodge/port/csv_reader.hpp"

namespace dodge::harness {

TruthTable TruthTable::read(const std::string& path) {
  const port::CsvTable t = port::read_csv(path);
  TruthTable table;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::vector<double>& r = t.rows[i];
    const std::string where = path + ":" + std::to_string(t.line_numbers[i]) + ": ";
    if (r.size() < 13) throw std::runtime_error(where + "expected t_s, id, kind, px..yaw columns");
    for (double v : r)
      if (!std::isfinite(v)) throw std::runtime_error(where + "NaN or infinite value");
    const int kind = static_cast<int>(r[2]);
    if (kind < 0 || kind > 2) throw std::runtime_error(where + "kind must be 0 (box), 1 (cylinder) or 2 (walker)");
    world::ObstacleState o;
    o.id = static_cast<int>(r[1]);
    o.kind = static_cast<world::ObstacleKind>(kind);
    o.center = Vec3(r[3], r[4], r[5]);
    o.velocity = Vec3(r[6], r[7], r[8]);
    o.extent = Vec3(r[9], r[10], r[11]);
    o.yaw_rad = r[12];
    table.by_time_[r[0]].push_back(o);
  }
  return table;
}

bool TruthTable::at(double t_s, std::vector<world::ObstacleState>& out) const {
  auto it = by_time_.lower_bound(t_s - 1e-6);
  if (it == by_time_.end() || std::abs(it->first - t_s) > 1e-6) return false;
  out = it->second;
  return true;
}

}  // namespace dodge::harness
