#include "dodge/harness/batch.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "dodge/port/progress_line.hpp"

namespace dodge::harness {
namespace {

void draw_progress(port::ProgressLine& progress, int done, int total, double elapsed_s,
                   double rtf) {
  const int width = 30;
  const int filled = total ? done * width / total : width;
  const double eta = done ? elapsed_s / done * (total - done) : 0.0;
  char line[160];
  std::snprintf(line, sizeof line, "[%.*s%*s] %d/%d runs  %.0f s elapsed  eta %.0f s  %.1fx real time",
                filled, "##############################", width - filled, "", done, total,
                elapsed_s, eta, rtf);
  progress.update(done, total, line);
}

}  // namespace

BatchResult run_batch(const world::Scenario& scenario, const PipelineParams& params,
                      const BatchOptions& options) {
  BatchResult batch;
  batch.runs.resize(static_cast<std::size_t>(options.runs));
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards done, the sums, the first error and stderr
  int done = 0;
  std::exception_ptr error;
  const auto start = std::chrono::steady_clock::now();
  port::ProgressLine progress;
  if (options.progress) draw_progress(progress, 0, options.runs, 0.0, 0.0);

  const auto worker = [&] {
    while (!stop) {
      const int i = next++;
      if (i >= options.runs) return;
      const std::uint64_t seed = options.first_seed + static_cast<std::uint64_t>(i);
      RunOptions run;
      run.out_dir = (std::filesystem::path(options.out_dir) / ("run-" + std::to_string(seed))).string();
      run.save_frames = options.save_frames;
      RunTiming timing;
      try {
        RunResult r = run_closed_loop(scenario, params, seed, run, &timing);
        std::lock_guard<std::mutex> lock(mutex);
        batch.runs[static_cast<std::size_t>(i)] = std::move(r);
        batch.sim_s += timing.sim_s;
        batch.run_wall_s += timing.wall_s;
        batch.run_cpu_s += timing.cpu_s;
        ++done;
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (options.progress)
          draw_progress(progress, done, options.runs, elapsed, batch.sim_s / std::max(batch.run_wall_s, 1e-9));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
      }
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min(options.jobs, options.runs));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (error) {
    if (options.progress) std::fputc('\n', stderr);
    std::rethrow_exception(error);
  }
  return batch;
}

}  // namespace dodge::harness
