#include "onboard_executive.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "dodge/math/rotation.hpp"
#include "net/socket.hpp"

namespace dodge::onboard {
namespace {

constexpr double kNever = -1e300;

PoseRecord pose_record(const PoseInput& p, const Vec3& v_w, std::uint64_t frame) {
  PoseRecord r;
  r.frame = frame;
  r.t_s = p.pose.t_s;
  r.arrival_s = p.arrival_s;
  r.p_w = p.pose.p_w;
  r.q_wb = p.pose.q_wb;
  r.v_w = v_w;
  r.sigma_p_w = p.pose.sigma_p_w;
  return r;
}

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

OnboardExecutive::OnboardExecutive(ExecutiveConfig config, DepthSource& source, Planner& planner,
                                   bebop::BebopLink* link, PoseReceiver* poses,
                                   BinaryLogWriter* log)
    : config_(config),
      source_(source),
      planner_(planner),
      link_(link),
      poses_(poses),
      log_(log),
      policy_(config.safety) {}

OnboardExecutive::~OnboardExecutive() { stop(); }

void OnboardExecutive::pin_to_cpu(int cpu, const char* thread_name, OnboardExecutive* self) {
  if (cpu < 0) return;
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  char line[120];
  if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0) {
    std::snprintf(line, sizeof line, "%s thread: cannot pin to cpu %d; running unpinned",
                  thread_name, cpu);
  } else {
    std::snprintf(line, sizeof line, "%s thread pinned to cpu %d", thread_name, cpu);
  }
  self->log_event(net::monotonic_s(), line);
}

void OnboardExecutive::start_inputs() {
  if (inputs_running_.exchange(true)) return;
  logger_ = std::thread([this] { log_loop(); });
  camera_ = std::thread([this] {
    pin_to_cpu(config_.camera_cpu, "camera", this);
    camera_loop();
  });
}

void OnboardExecutive::start_control() {
  if (control_running_.exchange(true)) return;
  control_ = std::thread([this] {
    pin_to_cpu(config_.control_cpu, "control", this);
    control_loop();
  });
}

void OnboardExecutive::stop() {
  control_running_.store(false);
  if (control_.joinable()) control_.join();
  const bool was_running = inputs_running_.exchange(false);
  if (camera_.joinable()) camera_.join();
  if (logger_.joinable()) logger_.join();  // drains what is left first
  (void)was_running;
}

bool OnboardExecutive::current_pose(PoseInput& out) const {
  if (poses_ != nullptr) {
    PoseSample s;
    if (!poses_->latest(s)) return false;
    out.pose = to_pose_estimate(s.message);
    out.state = to_mav_state(s.message);
    out.arrival_s = s.arrival_s;
    return true;
  }
  return replay_pose_.read(out);
}

bool OnboardExecutive::fresh_inputs(double now_s) const {
  PoseInput p;
  return current_pose(p) && now_s - p.arrival_s <= config_.safety.hover_pose_age_s &&
         now_s - last_depth_s_.load() <= config_.safety.hover_depth_age_s;
}

void OnboardExecutive::camera_loop() {
  std::uint64_t n = 0;
  while (inputs_running_.load()) {
    const SourceResult r = source_.next(frame_, 50);
    if (r == SourceResult::Timeout) continue;
    const double now = net::monotonic_s();
    if (r == SourceResult::End) {
      source_ended_.store(true);
      log_event(now, "depth source ended");
      return;
    }
    if (r == SourceResult::Error) {
      // The first error and every 100th after it: a failing camera must not flood the log.
      if (source_errors_.fetch_add(1) % 100 == 0) log_event(now, source_.error().c_str());
      continue;
    }
    PoseInput pose;
    Vec3 v_w = Vec3::Zero();
    if (frame_.has_pose) {
      pose.pose = frame_.pose;
      pose.state.t_s = frame_.pose.t_s;
      const EulerZyx e = euler_from_quaternion(frame_.pose.q_wb);
      pose.state.x << frame_.pose.p_w, frame_.v_w, e.roll, e.pitch, e.yaw;
      pose.state.gamma.setIdentity();
      pose.state.gamma *= 1e-4;
      pose.state.gamma.block<3, 3>(0, 0) = frame_.pose.sigma_p_w;
      pose.arrival_s = now;
      v_w = frame_.v_w;
      replay_pose_.publish(pose);
    } else if (!current_pose(pose)) {
      frames_without_pose_.fetch_add(1);
      continue;
    } else {
      v_w = pose.state.x.segment<3>(kVx);
    }
    {
      std::lock_guard<std::mutex> lock(planner_mutex_);
      planner_.on_depth(frame_.view(), frame_.intrinsics, pose.pose);
    }
    last_depth_s_.store(now);
    frames_.fetch_add(1);
    if (log_ != nullptr) {
      pose_log_.push(pose_record(pose, v_w, frame_.frame_number));
      if (config_.log_depth_every > 0 && n % static_cast<std::uint64_t>(config_.log_depth_every) == 0) {
        if (DepthSlot* slot = depth_log_.begin_push()) {
          const std::size_t pixels = static_cast<std::size_t>(frame_.width) * frame_.height;
          std::memcpy(slot->frame.pixels.get(), frame_.pixels.get(), pixels * 2);
          slot->frame.width = frame_.width;
          slot->frame.height = frame_.height;
          slot->frame.t_s = frame_.t_s;
          slot->frame.frame_number = frame_.frame_number;
          slot->frame.intrinsics = frame_.intrinsics;
          depth_log_.end_push();
        }
      }
    }
    ++n;
  }
}

SafetyDecision OnboardExecutive::control_step(double now_s) {
  PoseInput pose;
  const bool have_pose = current_pose(pose);
  const double last_depth = last_depth_s_.load();
  PlannerOutput out;
  if (have_pose && last_depth > kNever) {
    std::lock_guard<std::mutex> lock(planner_mutex_);
    out = planner_.on_control(now_s, pose.state, config_.goal);
  }
  SafetyInputs in;
  in.now_s = now_s;
  in.last_depth_s = last_depth;
  in.last_pose_s = have_pose ? pose.arrival_s : kNever;
  in.link_lost = link_ != nullptr && link_->link_lost();
  in.operator_stop = stop_requested_.load();
  in.have_plan = out.valid;
  in.planner_fallback = out.fallback;
  SafetyDecision d;
  {
    std::lock_guard<std::mutex> lock(policy_mutex_);
    d = policy_.decide(in);
  }
  const bebop::PilotingCommand cmd = piloting_for(d, out.u, config_.drone_limits);
  if (!config_.dry_run && link_ != nullptr) {
    link_->set_piloting(cmd);
    if (d.mode == FlightMode::Land) keep_landing();
  }
  control_steps_.fetch_add(1);

  if (log_ != nullptr) {
    ControlRecord r;
    r.t_s = now_s;
    r.x = pose.state.x;
    r.u = out.u;
    r.mode = static_cast<std::uint8_t>(d.mode);
    r.reason = static_cast<std::uint8_t>(d.reason);
    r.have_plan = out.valid;
    r.fallback = out.fallback;
    r.pcmd_flag = cmd.args().flag;
    r.roll = cmd.args().roll;
    r.pitch = cmd.args().pitch;
    r.yaw = cmd.args().yaw;
    r.gaz = cmd.args().gaz;
    if (link_ != nullptr) {
      const bebop::Telemetry t = link_->telemetry();
      r.flying_state = static_cast<std::uint8_t>(t.flying_state);
    }
    r.link_lost = in.link_lost;
    r.dry_run = config_.dry_run;
    r.depth_age_s = d.depth_age_s < 1e9 ? d.depth_age_s : 1e9;
    r.pose_age_s = d.pose_age_s < 1e9 ? d.pose_age_s : 1e9;
    r.solve_ms = out.solve_ms;
    r.planner_status = out.status;
    control_log_.push(r);
  }
  return d;
}

void OnboardExecutive::keep_landing() {
  // Landing until the drone says it has landed: re-sent whenever an attempt was given up.
  const bebop::Telemetry t = link_->telemetry();
  if (t.has_flying_state && t.flying_state == bebop::FlyingState::Landed) return;
  const bebop::CommandOutcome o =
      land_ticket_ == 0 ? bebop::CommandOutcome::GaveUp : link_->command_outcome(land_ticket_);
  if (o == bebop::CommandOutcome::GaveUp || o == bebop::CommandOutcome::Unknown) {
    land_ticket_ = link_->land();
    if (land_ticket_ != 0) land_commands_.fetch_add(1);
  }
}

void OnboardExecutive::control_loop() {
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.control_period_s * 1e9);
  std::int64_t slot_ns = net::monotonic_ns();
  while (control_running_.load()) {
    control_step(static_cast<double>(slot_ns) * 1e-9);
    slot_ns += period_ns;
    const std::int64_t now_ns = net::monotonic_ns();
    if (now_ns > slot_ns) {
      control_overruns_.fetch_add(1);
      slot_ns = now_ns;  // run the late step now, then keep the period from it
    }
    sleep_until_ns(slot_ns);
  }
}

void OnboardExecutive::log_event(double t_s, const char* text) {
  std::lock_guard<std::mutex> lock(event_mutex_);
  if (EventRecord* e = event_log_.begin_push()) {
    e->t_s = t_s;
    std::snprintf(e->text, sizeof e->text, "%s", text);
    event_log_.end_push();
  }
}

void OnboardExecutive::log_loop() {
  // Drains the rings every 20 ms; after the inputs stop, once more, then flushes.
  for (;;) {
    const bool last_round = !inputs_running_.load();
    if (log_ != nullptr) {
      while (const EventRecord* e = event_log_.front()) {
        log_->write_event(*e);
        event_log_.pop();
      }
      while (const PoseRecord* p = pose_log_.front()) {
        log_->write_pose(*p);
        pose_log_.pop();
      }
      while (const DepthSlot* s = depth_log_.front()) {
        log_->write_depth(s->frame.t_s, s->frame.frame_number, s->frame.view(),
                          s->frame.intrinsics);
        depth_log_.pop();
      }
      while (const ControlRecord* c = control_log_.front()) {
        log_->write_control(*c);
        control_log_.pop();
      }
    } else {
      while (event_log_.front() != nullptr) event_log_.pop();
    }
    if (last_round) break;
    struct timespec ts{0, 20000000L};
    ::nanosleep(&ts, nullptr);
  }
  if (log_ != nullptr) log_->flush();
}

bool OnboardExecutive::landing() const {
  std::lock_guard<std::mutex> lock(policy_mutex_);
  return policy_.landing();
}

SafetyReason OnboardExecutive::landing_reason() const {
  std::lock_guard<std::mutex> lock(policy_mutex_);
  return policy_.landing_reason();
}

ExecutiveStats OnboardExecutive::stats() const {
  ExecutiveStats s;
  s.frames = frames_.load();
  s.frames_without_pose = frames_without_pose_.load();
  s.source_errors = source_errors_.load();
  s.control_steps = control_steps_.load();
  s.control_overruns = control_overruns_.load();
  s.log_dropped = depth_log_.dropped() + pose_log_.dropped() + control_log_.dropped() +
                  event_log_.dropped();
  s.land_commands = land_commands_.load();
  return s;
}

}  // namespace dodge::onboard
