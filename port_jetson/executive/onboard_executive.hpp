#pragma once
// The onboard executive: a camera thread (depth -> detector + tracker at frame rate), a control
// thread (every 60 ms: the planner's command through the safety policy to the Bebop link) and a
// logging thread (the binary log), the first two pinned to their own cores. They share state
// through LatestValue (bounded lock) and SpscRing (lock-free, drop when full); nothing in the
// loops allocates: every buffer is made in the constructor.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include "bebop/link.hpp"
#include "executive/handoff.hpp"
#include "executive/planner.hpp"
#include "log/binary_log.hpp"
#include "pose/pose_receiver.hpp"
#include "safety/safety_policy.hpp"
#include "source/depth_source.hpp"

namespace dodge::onboard {

struct ExecutiveConfig {
  double control_period_s = 0.060;
  SafetyThresholds safety;
  Goal goal;
  bebop::DroneLimits drone_limits;  // the settings confirmed by the drone before take-off
  int camera_cpu = 0;               // -1: not pinned
  int control_cpu = 1;
  bool dry_run = false;             // decide and log everything, send nothing
  int log_depth_every = 1;          // log every n-th depth frame; 0: none
};

struct ExecutiveStats {
  std::uint64_t frames = 0;
  std::uint64_t frames_without_pose = 0;
  std::uint64_t source_errors = 0;
  std::uint64_t control_steps = 0;
  std::uint64_t control_overruns = 0;  // a step that ended after the next one was due
  std::uint64_t log_dropped = 0;
  std::uint64_t land_commands = 0;
};

// A pose as the threads use it: for the detector and for the MPC, with its arrival time.
struct PoseInput {
  PoseEstimate pose;
  MavState state;
  double arrival_s = 0.0;
};

class OnboardExecutive {
 public:
  // link and poses may be null (no drone; poses from a replay source). log may be null.
  OnboardExecutive(ExecutiveConfig config, DepthSource& source, Planner& planner,
                   bebop::BebopLink* link, PoseReceiver* poses, BinaryLogWriter* log);
  ~OnboardExecutive();
  OnboardExecutive(const OnboardExecutive&) = delete;
  OnboardExecutive& operator=(const OnboardExecutive&) = delete;

  // The camera and logging threads (the inputs flow, nothing is commanded yet).
  void start_inputs();
  // The control thread: from now on the safety policy's decisions go to the drone.
  void start_control();
  // Operator stop (SIGINT): only an atomic store, so a signal handler may call it.
  void request_stop() { stop_requested_.store(true); }
  void stop();

  // One control step at now_s (the control thread's body; tests call it directly).
  SafetyDecision control_step(double now_s);

  bool fresh_inputs(double now_s) const;  // depth and pose within their hover thresholds
  bool landing() const;
  SafetyReason landing_reason() const;
  bool source_ended() const { return source_ended_.load(); }
  double last_depth_s() const { return last_depth_s_.load(); }
  bool current_pose(PoseInput& out) const;
  ExecutiveStats stats() const;
  // A line for the log (and nothing else); thread-safe, bounded, truncated to 200 characters.
  void log_event(double t_s, const char* text);

 private:
  void camera_loop();
  void control_loop();
  void log_loop();
  void keep_landing();
  static void pin_to_cpu(int cpu, const char* thread_name, OnboardExecutive* self);

  ExecutiveConfig config_;
  DepthSource& source_;
  Planner& planner_;
  bebop::BebopLink* link_;
  PoseReceiver* poses_;
  BinaryLogWriter* log_;

  mutable std::mutex planner_mutex_;  // on_depth and on_control never run at once
  mutable std::mutex policy_mutex_;
  SafetyPolicy policy_;
  DepthFrame frame_;                  // the camera thread's buffer
  LatestValue<PoseInput> replay_pose_;
  std::atomic<double> last_depth_s_{-1e300};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> source_ended_{false};
  std::atomic<bool> inputs_running_{false};
  std::atomic<bool> control_running_{false};
  std::uint32_t land_ticket_ = 0;

  struct DepthSlot {
    DepthFrame frame;
  };
  SpscRing<DepthSlot, 4> depth_log_;
  SpscRing<PoseRecord, 64> pose_log_;
  SpscRing<ControlRecord, 64> control_log_;
  std::mutex event_mutex_;  // serialises the event ring's producers
  SpscRing<EventRecord, 32> event_log_;

  std::atomic<std::uint64_t> frames_{0}, frames_without_pose_{0}, source_errors_{0};
  std::atomic<std::uint64_t> control_steps_{0}, control_overruns_{0}, land_commands_{0};

  std::thread camera_;
  std::thread control_;
  std::thread logger_;
};

}  // namespace dodge::onboard
