// dodge-budget: the 2-core runtime budget runner (issue 9).
//
// Replays a recorded depth sequence (dodge-sim --save-frames output, or any replay-layout
// directory) through the onboard threading model for a given duration:
//   thread A, pinned to core 0: Pipeline::on_depth (detect + track) for every frame, paced in
//            real time at the sequence's frame rate;
//   thread B, pinned to core 1: Pipeline::on_control (predict + MPC step) every 60 ms, from the
//            state estimate the recorded poses give at that time.
// Both share the one Pipeline under a mutex (as dodge-onboard does); the time a thread waits for
// the other is reported apart from the compute time. It prints a table, writes budget.json, and
// exits 1 when a budget of the budgets file is broken (2 for bad input).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "budget/budget_config.hpp"
#include "budget/latency_stats.hpp"
#include "budget/realtime.hpp"
#include "dodge/params/pipeline_params_yaml.hpp"
#include "dodge/pipeline/pipeline.hpp"
#include "dodge/port/atomic_file.hpp"
#include "dodge/port/depth_sequence.hpp"
#include "dodge/port/progress_line.hpp"
#include "dodge/port/state_from_poses.hpp"

namespace {

using dodge::bench::monotonic_ns;
using dodge::bench::ns_to_ms;
using dodge::bench::sleep_until_ns;

struct Options {
  std::string input;
  std::string budgets_path;
  std::string params_path;
  std::string out_dir = ".";
  double duration_s = 0.0;  // 0: the sequence once
  double control_period_s = 0.060;
  bool has_goal = false;
  dodge::Vec3 goal = dodge::Vec3::Zero();
  bool pin = true;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "dodge-budget: %s\n", message.c_str());
  std::fprintf(stderr,
               "usage: dodge-budget --input DIR [--duration S] [--budgets FILE.yaml] "
               "[--params FILE.yaml] [--goal x,y,z] [--out DIR] [--no-pin]\n");
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--input") o.input = value();
    else if (arg == "--budgets") o.budgets_path = value();
    else if (arg == "--params") o.params_path = value();
    else if (arg == "--out") o.out_dir = value();
    else if (arg == "--no-pin") o.pin = false;
    else if (arg == "--duration") {
      const std::string v = value();
      char* end = nullptr;
      o.duration_s = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(o.duration_s > 0.0) || !std::isfinite(o.duration_s))
        usage_error("--duration: expected a positive number of seconds, got '" + v + "'");
    } else if (arg == "--goal") {
      const std::string v = value();
      double x, y, z;
      char tail;
      if (std::sscanf(v.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3 || !std::isfinite(x) ||
          !std::isfinite(y) || !std::isfinite(z))
        usage_error("--goal: expected x,y,z in metres, got '" + v + "'");
      o.goal = dodge::Vec3(x, y, z);
      o.has_goal = true;
    } else usage_error("unknown argument '" + arg + "'");
  }
  if (o.input.empty()) usage_error("--input DIR is required");
  return o;
}

struct Frame {
  std::vector<std::uint16_t> mm;
  dodge::PoseEstimate pose;
  double t_s = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse_options(argc, argv);
  dodge::bench::Budgets budgets;
  dodge::port::DepthSequence sequence;
  std::vector<Frame> frames;
  std::unique_ptr<dodge::Pipeline> pipeline;
  try {
    if (!opt.budgets_path.empty()) budgets = dodge::bench::read_budgets(opt.budgets_path);
    // The output directory first: a run must not end in "cannot create file".
    std::error_code ec;
    std::filesystem::create_directories(opt.out_dir, ec);
    if (ec || !std::filesystem::is_directory(opt.out_dir))
      throw std::runtime_error(opt.out_dir + ": cannot create the output directory");
    sequence = dodge::port::DepthSequence::open(opt.input);
    dodge::PipelineParams params;
    if (!opt.params_path.empty()) params = dodge::params::read_pipeline_params(opt.params_path);
    params.camera.set_intrinsics(sequence.camera().intrinsics);
    params.camera.width = sequence.camera().width;
    params.camera.height = sequence.camera().height;
    pipeline = std::make_unique<dodge::Pipeline>(params);
    if (pipeline->init_status() != dodge::Status::Ok) {
      std::fprintf(stderr, "dodge-budget: %s: pipeline parameters are invalid\n",
                   opt.params_path.empty() ? "(defaults)" : opt.params_path.c_str());
      return 2;
    }
    // Decode everything first: disk and PNG time must not count against the budgets.
    const std::size_t n = sequence.frames().size();
    if (n < 2) throw std::runtime_error(opt.input + ": needs at least 2 frames");
    frames.resize(n);
    dodge::port::ProgressLine progress;
    for (std::size_t i = 0; i < n; ++i) {
      sequence.read_frame(i, frames[i].mm);
      frames[i].pose = sequence.camera_pose_of(i);
      frames[i].t_s = sequence.frames()[i].t_s;
      if (i % 50 == 0 || i + 1 == n)
        progress.update(static_cast<long>(i + 1), static_cast<long>(n),
                        "dodge-budget: loading frames " + std::to_string(i + 1) + "/" +
                            std::to_string(n));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dodge-budget: %s\n", e.what());
    return 2;
  }

  const std::size_t n = frames.size();
  const double frame_period_s = (frames.back().t_s - frames.front().t_s) / static_cast<double>(n - 1);
  const double loop_length_s = frames.back().t_s - frames.front().t_s + frame_period_s;
  const double duration_s = opt.duration_s > 0.0 ? opt.duration_s : loop_length_s;
  const long total_frames = static_cast<long>(std::floor(duration_s / frame_period_s));
  const long total_controls = static_cast<long>(std::floor(duration_s / opt.control_period_s));
  const dodge::Vec3 goal_p =
      opt.has_goal ? opt.goal
                   : dodge::Vec3(frames[0].pose.p_w + frames[0].pose.q_wb * dodge::Vec3(8, 0, 0));
  dodge::Goal goal;
  goal.p_w = goal_p;

  // Preallocated result buffers: the threads' loops do not allocate.
  std::vector<double> detect_ms(total_frames, 0.0), detect_wait_ms(total_frames, 0.0);
  std::vector<double> mpc_ms(total_controls, 0.0), mpc_wait_ms(total_controls, 0.0);
  std::vector<double> end_to_end_ms(total_controls, -1.0);
  std::vector<std::int64_t> arrival_ns(total_frames, 0);
  long detect_misses = 0, mpc_misses = 0, late_frames = 0;
  std::atomic<long> newest_frame{-1};
  std::mutex pipeline_mutex;
  long control_statuses[8] = {};

  const std::int64_t start_ns = monotonic_ns() + 100000000LL;  // both threads start together
  const std::int64_t frame_period_ns = static_cast<std::int64_t>(frame_period_s * 1e9);
  const std::int64_t control_period_ns = static_cast<std::int64_t>(opt.control_period_s * 1e9);
  auto sequence_time = [&](long frame_index) {
    const long loop = frame_index / static_cast<long>(n);
    return frames[frame_index % n].t_s + static_cast<double>(loop) * loop_length_s;
  };

  std::thread camera_thread([&] {
    for (long i = 0; i < total_frames; ++i) {
      const std::int64_t arrival = start_ns + i * frame_period_ns;
      sleep_until_ns(arrival);
      const std::int64_t begin = monotonic_ns();
      if (begin - arrival > frame_period_ns) ++late_frames;  // the previous frame overran
      const Frame& f = frames[i % n];
      dodge::DepthImageView view{f.mm.data(), sequence.camera().width, sequence.camera().height,
                                 sequence.camera().width, sequence_time(i)};
      dodge::PoseEstimate pose = f.pose;
      pose.t_s = view.t_s;
      std::int64_t locked, done;
      {
        std::lock_guard<std::mutex> lock(pipeline_mutex);
        locked = monotonic_ns();
        if (i > 0 && i % static_cast<long>(n) == 0) pipeline->reset();  // the recording loops
        pipeline->on_depth(view, pose);
        done = monotonic_ns();
      }
      arrival_ns[i] = arrival;
      detect_wait_ms[i] = ns_to_ms(locked - begin);
      detect_ms[i] = ns_to_ms(done - locked);
      if (done - arrival > frame_period_ns) ++detect_misses;
      newest_frame.store(i, std::memory_order_release);
    }
  });
  std::thread control_thread([&] {
    dodge::InputVector command;
    for (long j = 0; j < total_controls; ++j) {
      const std::int64_t release = start_ns + (j + 1) * control_period_ns;
      sleep_until_ns(release);
      const std::int64_t begin = monotonic_ns();
      const long f = newest_frame.load(std::memory_order_acquire);
      const double elapsed_s = ns_to_ms(begin - start_ns) * 1e-3;
      const long loop = static_cast<long>(elapsed_s / loop_length_s);
      const double t = frames[0].t_s + elapsed_s;
      // The loop is one frame period longer than the poses cover: hold the last pose there.
      const double t_in_loop =
          std::min(t - static_cast<double>(loop) * loop_length_s, frames.back().t_s);
      const dodge::MavState state = dodge::port::state_from_poses(sequence.poses(), t_in_loop);
      dodge::MavState shifted = state;
      shifted.t_s = t;
      std::int64_t locked, done;
      dodge::Status status;
      {
        std::lock_guard<std::mutex> lock(pipeline_mutex);
        locked = monotonic_ns();
        status = pipeline->on_control(t, shifted, goal, &command);
        done = monotonic_ns();
      }
      ++control_statuses[static_cast<int>(status) & 7];
      mpc_wait_ms[j] = ns_to_ms(locked - begin);
      mpc_ms[j] = ns_to_ms(done - locked);
      if (done - release > control_period_ns) ++mpc_misses;
      if (f >= 0) end_to_end_ms[j] = ns_to_ms(done - arrival_ns[f]);
    }
  });
  bool pinned = false;
  if (opt.pin) {
    pinned = dodge::bench::pin_to_core(camera_thread, 0) && dodge::bench::pin_to_core(control_thread, 1);
    if (!pinned) std::fprintf(stderr, "dodge-budget: warning: could not pin the threads to cores 0 and 1\n");
  }
  std::fprintf(stderr, "dodge-budget: running %.1f s (%ld frames, %ld control steps)...\n",
               duration_s, total_frames, total_controls);
  camera_thread.join();
  control_thread.join();

  std::vector<double> e2e;
  for (double v : end_to_end_ms)
    if (v >= 0.0) e2e.push_back(v);
  const auto s_detect = dodge::bench::latency_stats(detect_ms);
  const auto s_detect_wait = dodge::bench::latency_stats(detect_wait_ms);
  const auto s_mpc = dodge::bench::latency_stats(mpc_ms);
  const auto s_mpc_wait = dodge::bench::latency_stats(mpc_wait_ms);
  const auto s_e2e = dodge::bench::latency_stats(e2e);

  struct Check {
    const char* name;
    double value, limit;
  };
  const Check checks[] = {
      {"detect_track_p99_ms", s_detect.p99_ms, budgets.detect_track_p99_ms},
      {"mpc_p99_ms", s_mpc.p99_ms, budgets.mpc_p99_ms},
      {"end_to_end_p99_ms", s_e2e.p99_ms, budgets.end_to_end_p99_ms},
      {"detect_deadline_misses", static_cast<double>(detect_misses),
       static_cast<double>(budgets.max_detect_deadline_misses)},
      {"mpc_deadline_misses", static_cast<double>(mpc_misses),
       static_cast<double>(budgets.max_mpc_deadline_misses)},
  };
  bool all_ok = true;
  std::printf("%-22s %8s %8s %8s %8s %8s\n", "stage (ms)", "count", "p50", "p75", "p99", "max");
  auto row = [](const char* name, const dodge::bench::LatencyStats& s) {
    std::printf("%-22s %8ld %8.3f %8.3f %8.3f %8.3f\n", name, s.count, s.p50_ms, s.p75_ms,
                s.p99_ms, s.max_ms);
  };
  row("detect+track", s_detect);
  row("  wait for lock", s_detect_wait);
  row("mpc (on_control)", s_mpc);
  row("  wait for lock", s_mpc_wait);
  row("frame -> command", s_e2e);
  std::printf("deadline misses: detect+track %ld of %ld (late frame starts %ld), mpc %ld of %ld\n",
              detect_misses, total_frames, late_frames, mpc_misses, total_controls);
  for (const Check& c : checks) {
    const bool ok = c.value <= c.limit;
    all_ok = all_ok && ok;
    std::printf("budget %-24s %10.3f <= %-10.3f %s\n", c.name, c.value, c.limit, ok ? "ok" : "BROKEN");
  }

  std::ostringstream json;
  json << "{\n  \"input\": \"" << opt.input << "\",\n  \"duration_s\": " << duration_s
       << ",\n  \"threads_pinned\": " << (pinned ? "true" : "false")
       << ",\n  \"hardware_concurrency\": " << std::thread::hardware_concurrency()
       << ",\n  \"detect_track\": " << dodge::bench::to_json(s_detect)
       << ",\n  \"detect_track_lock_wait\": " << dodge::bench::to_json(s_detect_wait)
       << ",\n  \"mpc\": " << dodge::bench::to_json(s_mpc)
       << ",\n  \"mpc_lock_wait\": " << dodge::bench::to_json(s_mpc_wait)
       << ",\n  \"end_to_end\": " << dodge::bench::to_json(s_e2e)
       << ",\n  \"deadline_misses\": {\"detect_track\": " << detect_misses
       << ", \"mpc\": " << mpc_misses << ", \"late_frame_starts\": " << late_frames << "}"
       << ",\n  \"mpc_status\": {";
  for (int k = 0; k < 7; ++k)
    json << (k ? ", " : "") << "\"" << dodge::to_string(static_cast<dodge::Status>(k)) << "\": "
         << control_statuses[k];
  json << "},\n  \"budgets\": {";
  for (std::size_t k = 0; k < sizeof checks / sizeof checks[0]; ++k)
    json << (k ? ", " : "") << "\"" << checks[k].name << "\": {\"value\": " << checks[k].value
         << ", \"limit\": " << checks[k].limit << ", \"ok\": "
         << (checks[k].value <= checks[k].limit ? "true" : "false") << "}";
  json << "},\n  \"ok\": " << (all_ok ? "true" : "false") << "\n}\n";
  try {
    dodge::port::AtomicFile out(opt.out_dir + "/budget.json");
    out.stream() << json.str();
    out.commit();
    std::printf("wrote %s/budget.json\n", opt.out_dir.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dodge-budget: %s\n", e.what());
    return 2;
  }
  return all_ok ? 0 : 1;
}
