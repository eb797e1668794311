#pragma once
// Percentiles of measured durations, for the budget runner's table and budget.json.
#include <string>
#include <vector>

namespace dodge::bench {

struct LatencyStats {
  long count = 0;
  double p50_ms = 0.0, p75_ms = 0.0, p99_ms = 0.0, max_ms = 0.0, mean_ms = 0.0;
};

// Nearest-rank percentiles (the smallest sample with at least p % of samples at or below it):
// every reported figure is a time that was actually measured. Empty input gives count 0.
LatencyStats latency_stats(std::vector<double> samples_ms);

// {"count": .., "p50_ms": .., "p75_ms": .., "p99_ms": .., "max_ms": .., "mean_ms": ..}
std::string to_json(const LatencyStats& s);

}  // namespace dodge::bench
