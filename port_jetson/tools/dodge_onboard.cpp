// dodge-onboard: flies a Parrot Bebop 2 with the dodge pipeline.
//   dodge-onboard --params FILE.yaml --goal x,y,z [--dry-run] [--replay DIR] [--drone IP]
//                 [--discovery-port N] [--pose-port N] [--log FILE] [--duration S] [--no-pin]
// Start-up: connect to the drone, set and confirm its limits, wait for fresh depth and pose,
// take off, then the executive flies until SIGINT (land), a safety landing or --duration.
// --dry-run runs all of it but sends the drone nothing (no settings, take-off or PCMD).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "bebop/link.hpp"
#include "config/onboard_config.hpp"
#include "executive/onboard_executive.hpp"
#include "executive/pipeline_planner.hpp"
#include "net/socket.hpp"
#include "pose/pose_receiver.hpp"
#ifdef DODGE_HAVE_REALSENSE
#include "realsense/realsense_source.hpp"
#endif
#ifdef DODGE_HAVE_REPLAY
#include "source/replay_source.hpp"
#endif

using namespace dodge;
using namespace dodge::onboard;

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

struct Args {
  std::string params, goal, replay, drone, log;
  bool dry_run = false, no_pin = false, has_log = false;
  int discovery_port = -1, pose_port = -1;
  double duration_s = 0.0;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "dodge-onboard: %s\n", message.c_str());
  std::fprintf(stderr,
               "usage: dodge-onboard --params FILE.yaml --goal x,y,z [--dry-run] [--replay DIR]\n"
               "                     [--drone IP] [--discovery-port N] [--pose-port N]\n"
               "                     [--log FILE] [--duration S] [--no-pin]\n");
  std::exit(2);
}

[[noreturn]] void fail(const std::string& message, int code = 1) {
  std::fprintf(stderr, "dodge-onboard: %s\n", message.c_str());
  std::exit(code);
}

int port_arg(const char* text, const char* name) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || v < 0 || v > 65535) {
    usage_error(std::string(name) + " '" + text + "' is not a port number");
  }
  return static_cast<int>(v);
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    const auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage_error(k + " needs a value");
      return argv[++i];
    };
    if (k == "--params") a.params = value();
    else if (k == "--goal") a.goal = value();
    else if (k == "--replay") a.replay = value();
    else if (k == "--drone") a.drone = value();
    else if (k == "--log") { a.log = value(); a.has_log = true; }
    else if (k == "--discovery-port") a.discovery_port = port_arg(value(), "--discovery-port");
    else if (k == "--pose-port") a.pose_port = port_arg(value(), "--pose-port");
    else if (k == "--duration") {
      const char* v = value();
      char* end = nullptr;
      a.duration_s = std::strtod(v, &end);
      if (end == v || *end != '\0' || !(a.duration_s > 0)) usage_error("--duration needs seconds > 0");
    } else if (k == "--dry-run") a.dry_run = true;
    else if (k == "--no-pin") a.no_pin = true;
    else usage_error("unknown argument '" + k + "'");
  }
  if (a.params.empty()) usage_error("--params FILE.yaml is required");
  if (a.goal.empty()) usage_error("--goal x,y,z is required");
  return a;
}

bool wait_for(const std::function<bool()>& cond, double timeout_s) {
  const double end = net::monotonic_s() + timeout_s;
  while (net::monotonic_s() < end) {
    if (cond()) return true;
    if (g_stop.load()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return cond();
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  OnboardConfig config;
  std::string error;
  if (!read_onboard_config(args.params, config, error)) fail(error, 2);
  // The core's sections of the same file; the camera section is then overridden by what the
  // depth source reports (the device's or the recording's intrinsics and size).
  PipelineParams params;
  if (!read_pipeline_sections(args.params, params, error)) fail(error, 2);
  Goal goal;
  if (!parse_goal(args.goal, goal.p_w)) usage_error("--goal '" + args.goal + "' is not x,y,z in metres");
  if (!args.drone.empty()) config.drone_address = args.drone;
  if (args.discovery_port >= 0) config.discovery_port = static_cast<std::uint16_t>(args.discovery_port);
  if (args.pose_port >= 0) config.pose_port = static_cast<std::uint16_t>(args.pose_port);
  if (args.has_log) config.log_path = args.log;
  if (args.no_pin) config.camera_cpu = config.control_cpu = -1;

  // The depth source: a recorded sequence in place of the camera, or the D435i.
  std::unique_ptr<DepthSource> source;
  if (!args.replay.empty()) {
#ifdef DODGE_HAVE_REPLAY
    auto replay = std::make_unique<ReplaySource>();
    if (!replay->open(args.replay)) fail(replay->error());
    source = std::move(replay);
#else
    fail("--replay: this build has no replay source (dodge_port_host was not built)");
#endif
  } else {
#ifdef DODGE_HAVE_REALSENSE
    auto camera = std::make_unique<RealSenseSource>(RealSenseConfig{});
    if (!camera->start()) fail(camera->error());
    params.camera.set_intrinsics(camera->intrinsics());
    source = std::move(camera);
#else
    fail("this build has no RealSense source (librealsense2 was not found): use --replay DIR");
#endif
  }
#ifdef DODGE_HAVE_REPLAY
  if (auto* replay = dynamic_cast<ReplaySource*>(source.get())) {
    params.camera.set_intrinsics(replay->intrinsics());
    params.camera.width = replay->width();
    params.camera.height = replay->height();
  }
#endif

  PipelinePlanner planner(params);
  if (planner.init_status() != Status::Ok) {
    fail(args.params + ": the pipeline parameters are invalid (" +
         to_string(planner.init_status()) + ")", 2);
  }
  const bebop::DroneLimits limits = drone_limits_from(params.mpc.limits);

  bebop::LinkConfig lc;
  lc.drone_address = config.drone_address;
  lc.discovery_port = config.discovery_port;
  lc.d2c_port = config.d2c_port;
  lc.bind_address = config.link_bind;
  lc.send_commands = !args.dry_run;
  bebop::BebopLink link(lc);
  if (!link.connect(error)) fail(error);
  std::printf("dodge-onboard: connected to the Bebop at %s (c2d port %u)%s\n",
              config.drone_address.c_str(), link.c2d_port(), args.dry_run ? ", dry run" : "");

  std::unique_ptr<PoseReceiver> poses;
  if (args.replay.empty()) {
    poses = std::make_unique<PoseReceiver>(config.pose_bind, config.pose_port,
                                           PoseGateLimits{config.pose_max_age_s, 0.05});
    if (!poses->start(error)) fail(error);
  }
  BinaryLogWriter log;
  if (!config.log_path.empty() && !log.open(config.log_path, error)) fail(error);

  ExecutiveConfig ec;
  ec.safety = config.safety;
  ec.goal = goal;
  ec.drone_limits = limits;
  ec.camera_cpu = config.camera_cpu;
  ec.control_cpu = config.control_cpu;
  ec.dry_run = args.dry_run;
  ec.log_depth_every = config.log_depth_every;
  OnboardExecutive exec(ec, *source, planner, &link, poses.get(),
                        config.log_path.empty() ? nullptr : &log);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const auto abort_start = [&](const std::string& why) {
    exec.stop();
    link.disconnect();
    fail(why);
  };
  if (!args.dry_run) {
    link.send_settings(limits);
    if (!wait_for([&] { return link.settings_confirmed(limits); }, config.settings_timeout_s)) {
      const bebop::Telemetry t = link.telemetry();
      char why[256];
      std::snprintf(why, sizeof why,
                    "the drone did not confirm its limits within %.0f s (asked tilt %.1f deg, "
                    "vz %.2f m/s, yaw rate %.0f deg/s; it reports %.1f, %.2f, %.0f)",
                    config.settings_timeout_s, limits.max_tilt_deg, limits.max_vertical_speed_mps,
                    limits.max_rotation_speed_deg_s, t.limits.max_tilt_deg,
                    t.limits.max_vertical_speed_mps, t.limits.max_rotation_speed_deg_s);
      abort_start(why);
    }
    const int battery = link.telemetry().battery_percent;
    if (battery >= 0 && battery < config.min_battery_percent) {
      abort_start("battery at " + std::to_string(battery) + " %, below min_battery_percent " +
                  std::to_string(config.min_battery_percent));
    }
  }
  exec.start_inputs();
  if (!wait_for([&] { return exec.fresh_inputs(net::monotonic_s()); }, config.inputs_timeout_s)) {
    abort_start(g_stop.load() ? "stopped before take-off"
                              : "no fresh depth and pose within " +
                                    std::to_string(static_cast<int>(config.inputs_timeout_s)) + " s");
  }
  if (!args.dry_run) {
    link.take_off();
    const bool up = wait_for([&] {
      const bebop::FlyingState s = link.telemetry().flying_state;
      return s == bebop::FlyingState::Hovering || s == bebop::FlyingState::Flying;
    }, config.take_off_timeout_s);
    if (!up) {
      link.land();
      abort_start("the drone did not report hovering within the take-off timeout");
    }
  }
  std::printf("dodge-onboard: %s; flying to (%.2f, %.2f, %.2f)\n",
              args.dry_run ? "dry run, nothing is sent" : "airborne", goal.p_w.x(), goal.p_w.y(),
              goal.p_w.z());
  exec.start_control();

  const double start_s = net::monotonic_s();
  double next_report_s = start_s + 1.0;
  double landing_since_s = -1.0;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double now = net::monotonic_s();
    if (g_stop.load() || (args.duration_s > 0 && now - start_s >= args.duration_s)) {
      exec.request_stop();
    }
    if (exec.landing() && landing_since_s < 0) {
      landing_since_s = now;
      std::printf("dodge-onboard: landing (%s)\n", to_string(exec.landing_reason()));
    }
    if (landing_since_s >= 0) {
      const bebop::Telemetry t = link.telemetry();
      // A dry run has nothing to wait for; a flight ends when the drone says it has landed.
      if (args.dry_run || (t.has_flying_state && t.flying_state == bebop::FlyingState::Landed)) break;
      if (now - landing_since_s > config.land_timeout_s) {
        std::fprintf(stderr, "dodge-onboard: the drone has not reported landed after %.0f s\n",
                     config.land_timeout_s);
        break;
      }
    }
    if (now >= next_report_s) {
      next_report_s += 1.0;
      const bebop::Telemetry t = link.telemetry();
      const ExecutiveStats s = exec.stats();
      const StaticMapStats m = planner.map_stats();
      std::printf("dodge-onboard: t=%.0f s  frames %llu  steps %llu  overruns %llu  "
                  "map cells %d  static boxes %d  faces %d  %s  battery %d %%  altitude %.2f m%s\n",
                  now - start_s, static_cast<unsigned long long>(s.frames),
                  static_cast<unsigned long long>(s.control_steps),
                  static_cast<unsigned long long>(s.control_overruns), m.cells, m.boxes, m.faces,
                  to_string(t.flying_state), t.battery_percent, t.altitude_m,
                  link.link_lost() ? "  LINK LOST" : "");
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(150));  // a last logged step
  const SafetyReason reason = exec.landing_reason();
  exec.stop();
  if (poses) poses->stop();
  link.disconnect();
  log.close();
  const ExecutiveStats s = exec.stats();
  std::printf("dodge-onboard: done (%s): %llu frames, %llu control steps, %llu overruns, "
              "%llu log records dropped, %d map cells at the end%s%s\n",
              to_string(reason), static_cast<unsigned long long>(s.frames),
              static_cast<unsigned long long>(s.control_steps),
              static_cast<unsigned long long>(s.control_overruns),
              static_cast<unsigned long long>(s.log_dropped), planner.map_stats().cells,
              config.log_path.empty() ? "" : ", log ", config.log_path.c_str());
  // An operator stop, or a replay that ran out, is a normal end; any other landing is not.
  const bool normal = reason == SafetyReason::OperatorStop ||
                      (exec.source_ended() && reason == SafetyReason::InputsLost);
  return normal ? 0 : 3;
}
