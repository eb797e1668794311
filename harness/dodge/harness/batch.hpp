#pragma once
// Runs seeds S..S+R-1 of a scenario on J worker threads with a progress bar on stderr, and
// collects their results in seed order.
#include <cstdint>
#include <string>
#include <vector>

#include "dodge/harness/closed_loop.hpp"

namespace dodge::harness {

struct BatchOptions {
  std::uint64_t first_seed = 1;
  int runs = 1;
  int jobs = 1;
  std::string out_dir;
  bool save_frames = false;
  bool progress = true;
};

struct BatchResult {
  std::vector<RunResult> runs;  // in seed order
  double sim_s = 0.0;           // simulated seconds, summed over runs
  double run_wall_s = 0.0;      // wall seconds the runs took, summed (one core each)
  double run_cpu_s = 0.0;       // CPU seconds of the runs' threads, summed
};

// Throws the first run's exception (an I/O failure) after the other workers have stopped.
BatchResult run_batch(const world::Scenario& scenario, const PipelineParams& params,
                      const BatchOptions& options);

}  // namespace dodge::harness
