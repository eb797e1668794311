#include "budget/latency_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace dodge::bench {
namespace {
double nearest_rank(const std::vector<double>& sorted, double percent) {
  const double rank = std::ceil(percent / 100.0 * static_cast<double>(sorted.size()));
  const std::size_t index = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return sorted[std::min(index, sorted.size() - 1)];
}
}  // namespace

LatencyStats latency_stats(std::vector<double> samples_ms) {
  LatencyStats s;
  if (samples_ms.empty()) return s;
  std::sort(samples_ms.begin(), samples_ms.end());
  s.count = static_cast<long>(samples_ms.size());
  s.p50_ms = nearest_rank(samples_ms, 50.0);
  s.p75_ms = nearest_rank(samples_ms, 75.0);
  s.p99_ms = nearest_rank(samples_ms, 99.0);
  s.max_ms = samples_ms.back();
  s.mean_ms = std::accumulate(samples_ms.begin(), samples_ms.end(), 0.0) / s.count;
  return s;
}

std::string to_json(const LatencyStats& s) {
  char text[256];
  std::snprintf(text, sizeof text,
                "{\"count\": %ld, \"p50_ms\": %.4f, \"p75_ms\": %.4f, \"p99_ms\": %.4f, "
                "\"max_ms\": %.4f, \"mean_ms\": %.4f}",
                s.count, s.p50_ms, s.p75_ms, s.p99_ms, s.max_ms, s.mean_ms);
  return text;
}

}  // namespace dodge::bench
