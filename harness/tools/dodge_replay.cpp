// dodge-replay: the detector, the tracker and the static map (with --goal the MPC, open loop)
// over a recorded depth sequence (harness/README.md: the replay layout, or TUM RGB-D's).
//   dodge-replay --input DIR [--out DIR] [--viz] [--goal x,y,z] [--params FILE.yaml]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "cli_args.hpp"
#include "dodge/harness/replay_viz.hpp"
#include "dodge/harness/run_logs.hpp"
#include "dodge/harness/run_metrics.hpp"
#include "dodge/harness/static_map_log.hpp"
#include "dodge/harness/summary.hpp"
#include "dodge/harness/truth_table.hpp"
#include "dodge/params/pipeline_params_yaml.hpp"
#include "dodge/port/csv_writer.hpp"
#include "dodge/port/depth_sequence.hpp"
#include "dodge/port/progress_line.hpp"
#include "dodge/port/state_from_poses.hpp"

namespace fs = std::filesystem;
using namespace dodge;

namespace {

constexpr const char* kUsage =
    "usage: dodge-replay --input DIR [--out DIR] [--viz] [--goal x,y,z] [--params FILE.yaml]\n";
constexpr double kControlPeriodS = 0.06;

Vec3 parse_goal(const std::string& text) {
  std::stringstream in(text);
  Vec3 g;
  char c1 = 0, c2 = 0;
  if (!(in >> g.x() >> c1 >> g.y() >> c2 >> g.z()) || c1 != ',' || c2 != ',' || !g.allFinite())
    throw std::invalid_argument("--goal expects x,y,z in metres, got '" + text + "'");
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const harness::CliArgs args(argc, argv, {"--input", "--out", "--goal", "--params"},
                                {"--viz", "--help"});
    if (args.has("--help")) {
      std::cout << kUsage;
      return 0;
    }
    if (!args.has("--input")) throw std::invalid_argument("--input is required");
    const bool with_goal = args.has("--goal");
    Goal goal;
    if (with_goal) goal.p_w = parse_goal(args.text("--goal"));
    // Everything checkable without decoding images fails here, before any output.
    const port::DepthSequence seq = port::DepthSequence::open(args.text("--input"));
    PipelineParams params;
    if (args.has("--params")) params = params::read_pipeline_params(args.text("--params"));
    params.camera.set_intrinsics(seq.camera().intrinsics);
    params.camera.width = seq.camera().width;
    params.camera.height = seq.camera().height;
    auto pipeline = std::make_unique<Pipeline>(params);
    if (!ok(pipeline->init_status()))
      throw std::runtime_error("the pipeline parameters are invalid for this camera (" +
                               std::string(to_string(pipeline->init_status())) + ")");
    harness::TruthTable truth;
    const bool with_truth = !seq.truth_path().empty();
    if (with_truth) truth = harness::TruthTable::read(seq.truth_path());

    const std::string out = args.text("--out", "replay-out");
    const std::string partial = out + ".partial";
    fs::remove_all(partial);
    fs::create_directories(partial);
    if (args.has("--viz")) fs::create_directories(fs::path(partial) / "viz");
    harness::PerceptionLogs logs(partial);
    harness::StaticMapLog static_map(partial);
    port::CsvWriter timing((fs::path(partial) / "timing.csv").string(),
                           {"t_s", "frame", "depth_us", "mpc_us", "static_cells"});
    std::unique_ptr<port::CsvWriter> errors, plans, controls;
    std::unique_ptr<harness::StaticBoxLog> static_boxes;
    if (with_truth)
      errors = std::make_unique<port::CsvWriter>((fs::path(partial) / "errors.csv").string(),
                                                 std::vector<std::string>{"t_s", "frame", "track_id", "obstacle_id", "pos_err_m", "vel_err_mps"});
    if (with_goal)
      plans = std::make_unique<port::CsvWriter>((fs::path(partial) / "plans.csv").string(),
                                                std::vector<std::string>{"t_s", "stage", "t_stage_s", "px", "py", "pz", "vx", "vy", "vz", "status"});
    if (with_goal) {
      controls = std::make_unique<port::CsvWriter>(
          (fs::path(partial) / "controls.csv").string(),
          std::vector<std::string>{"t_s", "frame", "status", "obstacles", "qp_iterations", "fallback",
                                   "static_boxes", "static_faces", "static_slack_m", "min_static_margin_m",
                                   "waypoint_x", "waypoint_y", "waypoint_z"});
      static_boxes = std::make_unique<harness::StaticBoxLog>(partial);
    }

    harness::RunResult scores;
    harness::StaticUsage static_usage;
    std::vector<std::uint16_t> mm;
    std::vector<world::ObstacleState> obstacles;
    std::vector<harness::TrackSample> samples;
    std::vector<harness::TrackError> frame_errors;
    std::vector<double> depth_us;
    double next_control_t = seq.frames().empty() ? 0.0 : seq.frames().front().t_s;
    const std::size_t n = seq.frames().size();
    port::ProgressLine progress;
    for (std::size_t i = 0; i < n; ++i) {
      const port::FrameRef& f = seq.frames()[i];
      seq.read_frame(i, mm);
      const DepthImageView view{mm.data(), seq.camera().width, seq.camera().height, seq.camera().width, f.t_s};
      const PoseEstimate pose = seq.camera_pose_of(i);
      const auto start = std::chrono::steady_clock::now();
      const Status st = pipeline->on_depth(view, pose);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
      if (st == Status::InvalidInput)
        throw std::runtime_error(f.path + ": the pipeline refused the frame or its pose (invalid_input)");
      depth_us.push_back(us);
      logs.detections(f.t_s, f.index, pipeline->detections());
      logs.tracks(f.t_s, f.index, pipeline->tracks());
      static_map.frame(f.t_s, f.index, pipeline->static_map());
      double mpc_us = 0.0;
      if (with_goal && f.t_s + 1e-9 >= next_control_t) {
        next_control_t += kControlPeriodS;
        InputVector u;
        const auto s0 = std::chrono::steady_clock::now();
        const Status cs = pipeline->on_control(f.t_s, port::state_from_poses(seq.poses(), f.t_s), goal, &u);
        mpc_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - s0).count();
        const plan::MpcPlan& p = pipeline->plan();
        const plan::MpcInfo& info = pipeline->mpc_info();
        const std::string outcome = info.fallback ? "fallback" : to_string(cs);
        controls->row_text({port::format_number(f.t_s), std::to_string(f.index), outcome,
                            std::to_string(info.num_obstacles), std::to_string(info.qp_iterations),
                            info.fallback ? "1" : "0", std::to_string(info.num_static_boxes),
                            std::to_string(info.num_static_faces), port::format_number(info.static_slack),
                            port::format_number(info.min_static_margin),
                            port::format_number(pipeline->info().waypoint_w.x()),
                            port::format_number(pipeline->info().waypoint_w.y()),
                            port::format_number(pipeline->info().waypoint_w.z())});
        static_boxes->step(f.t_s, pipeline->static_boxes());
        static_usage.add(info);
        for (int k = 0; k <= p.num_stages; ++k)
          plans->row_text({port::format_number(f.t_s), std::to_string(k), port::format_number(p.t0_s + k * p.dt_s),
                           port::format_number(p.x[k][kPx]), port::format_number(p.x[k][kPy]),
                           port::format_number(p.x[k][kPz]), port::format_number(p.x[k][kVx]),
                           port::format_number(p.x[k][kVy]), port::format_number(p.x[k][kVz]),
                           outcome});
      }
      timing.row({f.t_s, static_cast<double>(f.index), us, mpc_us,
                  static_cast<double>(pipeline->info().num_static_cells)});
      if (with_truth && truth.at(f.t_s, obstacles)) {
        samples.clear();
        for (const Track& tr : pipeline->tracks())
          samples.push_back(harness::TrackSample{tr.id, tr.confirmed(), tr.p_w(), tr.v_w(),
                                                 tr.last_matched_t_s == tr.t_s});
        harness::score_tracks(obstacles, samples, 0.5, nullptr, scores, &frame_errors);
        for (const harness::TrackError& e : frame_errors)
          errors->row({f.t_s, static_cast<double>(f.index), static_cast<double>(e.track_id),
                       static_cast<double>(e.obstacle_id), e.pos_err_m, e.vel_err_mps});
      }
      if (args.has("--viz")) {
        char name[32];
        std::snprintf(name, sizeof name, "viz/%06d.png", f.index);
        harness::write_overlay((fs::path(partial) / name).string(), view, seq.camera().intrinsics, pose, *pipeline);
      }
      if (n > 100 && (i % 50 == 0 || i + 1 == n))
        progress.update(static_cast<long>(i + 1), static_cast<long>(n),
                        "dodge-replay: frame " + std::to_string(i + 1) + "/" + std::to_string(n));
    }
    logs.commit();
    static_map.finish(pipeline->static_map());
    timing.commit();
    if (errors) errors->commit();
    if (plans) plans->commit();
    if (controls) controls->commit();
    if (static_boxes) static_boxes->commit();
    fs::remove_all(out);
    fs::rename(partial, out);

    const harness::Percentiles p = harness::percentiles(depth_us);
    std::printf("dodge-replay: %zu frames -> %s\n  on_depth us p50/p75/p99/max: %.0f / %.0f / %.0f / %.0f\n",
                n, out.c_str(), p.p50, p.p75, p.p99, p.max);
    std::printf("  static map: %d reported cells at the end, %ld snapshots in static_map.csv\n",
                pipeline->static_map().info().num_reported, static_map.snapshots());
    if (with_goal)
      std::printf("  static boxes / faces per MPC step %.1f / %.1f, static slack max %.4f m "
                  "(%ld of %ld steps > 1e-6 m)\n",
                  static_usage.mean_boxes(), static_usage.mean_faces(), static_usage.max_slack_m,
                  static_usage.slack_steps, static_usage.steps);
    if (with_truth) {
      const harness::Summary s = harness::summarise("replay", {scores});
      std::printf("  track position RMSE %.3f m, velocity RMSE %.3f m/s over %zu matched samples\n",
                  s.track_pos_rmse_m, s.track_vel_rmse_mps, scores.track_pos_err_m.size());
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "dodge-replay: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dodge-replay: %s\n", e.what());
    return 2;
  }
}
