#include "budget/budget_config.hpp"

#include "dodge/params/yaml_reader.hpp"

namespace dodge::bench {

Budgets read_budgets(const std::string& path) {
  const YAML::Node root = params::load_yaml_file(path);
  params::MapReader map(root, path, "");
  Budgets b;
  b.detect_track_p99_ms = map.number("detect_track_p99_ms", b.detect_track_p99_ms);
  b.mpc_p99_ms = map.number("mpc_p99_ms", b.mpc_p99_ms);
  b.end_to_end_p99_ms = map.number("end_to_end_p99_ms", b.end_to_end_p99_ms);
  b.max_detect_deadline_misses =
      map.integer("max_detect_deadline_misses", static_cast<int>(b.max_detect_deadline_misses));
  b.max_mpc_deadline_misses =
      map.integer("max_mpc_deadline_misses", static_cast<int>(b.max_mpc_deadline_misses));
  map.require(b.detect_track_p99_ms > 0.0, "detect_track_p99_ms", "must be positive");
  map.require(b.mpc_p99_ms > 0.0, "mpc_p99_ms", "must be positive");
  map.require(b.end_to_end_p99_ms > 0.0, "end_to_end_p99_ms", "must be positive");
  map.require(b.max_detect_deadline_misses >= 0, "max_detect_deadline_misses", "must be >= 0");
  map.require(b.max_mpc_deadline_misses >= 0, "max_mpc_deadline_misses", "must be >= 0");
  map.finish();
  return b;
}

}  // namespace dodge::bench
