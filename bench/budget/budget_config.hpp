#pragma once
// The runtime budgets dodge-budget checks, from a YAML file (bench/budget/budgets.yaml).
#include <string>

namespace dodge::bench {

struct Budgets {
  double detect_track_p99_ms = 2.0;   // on_depth (detect + track), per frame
  double mpc_p99_ms = 5.0;            // on_control (predict + MPC step), per control step
  double end_to_end_p99_ms = 80.0;    // frame arrival -> the command that first used it
  long max_detect_deadline_misses = 0;  // frames whose detect + track exceeded 1 / rate
  long max_mpc_deadline_misses = 0;     // control steps that exceeded the 60 ms period
};

// Strict: unknown keys and non-positive values are errors naming the file, line and key
// (throws dodge::params::YamlError).
Budgets read_budgets(const std::string& path);

}  // namespace dodge::bench
