// The executive end to end against the fake drone on 127.0.0.1: the commands that reach the
// drone in each safety state, landing on operator stop, lost inputs and link loss, and no
// allocation in its loops.
#include <catch2/catch.hpp>

#include <unistd.h>

#include "bebop_test_support.hpp"
#include "executive/onboard_executive.hpp"
#include "scripted_inputs.hpp"
#include "support/allocation_counter.hpp"

using namespace dodge;
using namespace dodge::onboard;
using bebop::FlyingState;
using test::wait_until;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Flight {
  bebop::FakeBebop drone{bebop::FakeBebopConfig{}};
  std::unique_ptr<bebop::BebopLink> link;
  test::ScriptedSource source;
  test::ScriptedPlanner planner;
  ExecutiveConfig config;
  std::unique_ptr<OnboardExecutive> exec;

  explicit Flight(int link_loss_ms = 5000) {
    std::string error;
    REQUIRE(drone.start(error));
    bebop::LinkConfig lc = test::loopback_link(drone);
    lc.link_loss_timeout_ms = link_loss_ms;
    link = std::make_unique<bebop::BebopLink>(lc);
    REQUIRE(link->connect(error));
    config.drone_limits = bebop::DroneLimits{12.0, 1.0, 90.0};
    config.camera_cpu = config.control_cpu = -1;
    config.goal.p_w = Vec3(5, 0, 1);
    InputVector u, fb;
    u << 6 * kDeg, 3 * kDeg, 0.5, -45 * kDeg;
    fb << 0, -6 * kDeg, 0, 0;
    planner.set_command(u, fb);
    exec = std::make_unique<OnboardExecutive>(config, source, planner, link.get(), nullptr, nullptr);
  }

  void take_off() {
    REQUIRE(link->send_settings(config.drone_limits) != 0);
    REQUIRE(wait_until([&] { return link->settings_confirmed(config.drone_limits); }, 2000));
    exec->start_inputs();
    REQUIRE(wait_until([&] { return exec->fresh_inputs(net::monotonic_s()); }, 2000));
    link->take_off();
    REQUIRE(wait_until([&] { return drone.flying_state() == FlyingState::Hovering; }, 2000));
    exec->start_control();
  }

  bool drone_gets(int roll, int pitch, int yaw, int gaz, int flag, int timeout_ms = 1000) {
    return wait_until([&] {
      const bebop::PcmdArgs a = drone.last_pcmd();
      return a.roll == roll && a.pitch == pitch && a.yaw == yaw && a.gaz == gaz && a.flag == flag;
    }, timeout_ms);
  }

  int landings() const {
    int n = 0;
    for (const auto& c : drone.commands()) n += c.message.id == bebop::MessageId::Landing;
    return n;
  }
};

}  // namespace

TEST_CASE("the executive flies the planner's command, hovers on stale depth, lands on stop") {
  Flight f;
  f.take_off();
  // u = [6 deg, 3 deg, 0.5 m/s, -45 deg/s] of [12 deg, 12 deg, 1 m/s, 90 deg/s].
  CHECK(f.drone_gets(50, 25, 50, 50, 1));
  CHECK(f.planner.depth_calls.load() > 0);

  f.source.paused = true;  // the camera stops
  CHECK(f.drone_gets(0, 0, 0, 0, 0, 500));
  f.source.paused = false;
  CHECK(f.drone_gets(50, 25, 50, 50, 1, 500));

  f.planner.fallback = true;  // the MPC falls back: its fallback command
  CHECK(f.drone_gets(0, -50, 0, 0, 1, 500));
  f.planner.fallback = false;

  f.exec->request_stop();
  CHECK(f.drone_gets(0, 0, 0, 0, 0, 500));
  REQUIRE(wait_until([&] { return f.drone.flying_state() == FlyingState::Landed; }, 2000));
  CHECK(f.exec->landing_reason() == SafetyReason::OperatorStop);
  CHECK(f.landings() == 1);
  f.exec->stop();
  const ExecutiveStats s = f.exec->stats();
  CHECK(s.control_steps > 5);
  CHECK(s.control_overruns == 0);
}

TEST_CASE("the executive lands when the camera is gone for a second") {
  Flight f;
  f.take_off();
  REQUIRE(f.drone_gets(50, 25, 50, 50, 1));
  f.source.ended = true;
  const double t0 = net::monotonic_s();
  REQUIRE(wait_until([&] { return f.landings() == 1; }, 2500));
  const double dt = net::monotonic_s() - t0;
  CHECK(dt > 0.9);
  CHECK(dt < 1.5);
  CHECK(f.exec->landing_reason() == SafetyReason::InputsLost);
  REQUIRE(wait_until([&] { return f.drone.flying_state() == FlyingState::Landed; }, 2000));
  CHECK(f.drone.last_pcmd().flag == 0);
  f.exec->stop();
}

TEST_CASE("the executive lands on link loss and keeps asking until the drone hears it") {
  Flight f(400);
  f.take_off();
  REQUIRE(f.drone_gets(50, 25, 50, 50, 1));
  f.drone.set_silent(true);
  REQUIRE(wait_until([&] { return f.exec->landing(); }, 2000));
  CHECK(f.exec->landing_reason() == SafetyReason::LinkLost);
  // The Landing frames of the silence are lost; after 6 tries the link gives up and the
  // executive asks again.
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  f.drone.set_silent(false);
  REQUIRE(wait_until([&] { return f.drone.flying_state() == FlyingState::Landed; }, 3000));
  CHECK(f.landings() == 1);  // once, however many times it was sent
  CHECK(f.exec->stats().land_commands >= 2);
  f.exec->stop();
}

TEST_CASE("a dry run decides and logs but sends nothing") {
  bebop::FakeBebop drone{bebop::FakeBebopConfig{}};
  std::string error;
  REQUIRE(drone.start(error));
  bebop::LinkConfig lc = test::loopback_link(drone);
  lc.send_commands = false;
  bebop::BebopLink link(lc);
  REQUIRE(link.connect(error));
  test::ScriptedSource source;
  test::ScriptedPlanner planner;
  ExecutiveConfig config;
  config.dry_run = true;
  config.camera_cpu = config.control_cpu = -1;
  const std::string path = "/tmp/dodge_test_exec_" + std::to_string(::getpid()) + ".bin";
  BinaryLogWriter log;
  REQUIRE(log.open(path, error));
  {
    OnboardExecutive exec(config, source, planner, &link, nullptr, &log);
    exec.start_inputs();
    exec.start_control();
    REQUIRE(wait_until([&] { return planner.control_calls.load() > 5; }, 2000));
    exec.request_stop();
    REQUIRE(wait_until([&] { return exec.landing(); }, 500));
    exec.stop();
  }
  log.close();
  link.disconnect();
  CHECK(drone.pcmd_count() == 0);
  for (const auto& c : drone.commands()) CHECK(c.message.id != bebop::MessageId::Landing);
  BinaryLogReader reader;
  REQUIRE(reader.open(path, error));
  LogRecord r;
  int depth = 0, pose = 0, control = 0, land = 0;
  while (reader.next(r)) {
    depth += r.type == LogRecordType::Depth;
    pose += r.type == LogRecordType::Pose;
    if (r.type == LogRecordType::Control) {
      ++control;
      CHECK(r.control.dry_run == 1);
      land += r.control.mode == static_cast<std::uint8_t>(FlightMode::Land);
    }
  }
  CHECK(reader.error().empty());
  CHECK(depth > 5);
  CHECK(pose == depth);
  CHECK(control > 5);
  CHECK(land >= 1);
  std::remove(path.c_str());
}

TEST_CASE("the executive's loops allocate nothing once running") {
  test::ScriptedSource source;
  test::ScriptedPlanner planner;
  ExecutiveConfig config;
  config.camera_cpu = config.control_cpu = -1;
  config.control_period_s = 0.02;
  const std::string path = "/tmp/dodge_test_noalloc_" + std::to_string(::getpid()) + ".bin";
  BinaryLogWriter log;
  std::string error;
  REQUIRE(log.open(path, error));
  OnboardExecutive exec(config, source, planner, nullptr, nullptr, &log);
  exec.start_inputs();
  exec.start_control();
  REQUIRE(wait_until([&] { return planner.control_calls.load() > 3; }, 2000));
  const int depth_before = planner.depth_calls.load();
  const int control_before = planner.control_calls.load();
  REQUIRE_NO_ALLOCATIONS({ ::usleep(400000); });
  CHECK(planner.depth_calls.load() - depth_before >= 15);
  CHECK(planner.control_calls.load() - control_before >= 10);
  exec.stop();
  log.close();
  std::remove(path.c_str());
}
