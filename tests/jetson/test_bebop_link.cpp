// The Bebop link against the fake drone on 127.0.0.1: handshake, settings, take-off, 40 Hz
// PCMD, landing, lossy links, link loss, refusals and malformed input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sys/socket.h>
#include <vector>

#include "bebop_test_support.hpp"
#include "bebop/frame.hpp"

using namespace dodge::bebop;
using dodge::test::loopback_link;
using dodge::test::wait_until;

TEST_CASE("connect, confirm settings, take off, fly PCMD at 40 Hz and land") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  BebopLink link(loopback_link(drone));
  REQUIRE(link.connect(error));
  CHECK(drone.handshakes() == 1);
  CHECK(link.c2d_port() == drone.c2d_port());

  // The state queries of connect() bring the flying state and the battery.
  REQUIRE(wait_until([&] { return link.telemetry().battery_percent == 87; }, 2000));
  CHECK(link.telemetry().flying_state == FlyingState::Landed);

  const DroneLimits wanted{12.0, 1.0, 90.0};
  CHECK_FALSE(link.settings_confirmed(wanted));
  const std::uint32_t ticket = link.send_settings(wanted);
  REQUIRE(ticket != 0);
  REQUIRE(wait_until([&] { return link.settings_confirmed(wanted); }, 2000));
  CHECK(link.command_outcome(ticket) == CommandOutcome::Acknowledged);

  const std::uint32_t take_off = link.take_off();
  REQUIRE(wait_until([&] { return link.telemetry().flying_state == FlyingState::Hovering; }, 2000));
  CHECK(link.command_outcome(take_off) == CommandOutcome::Acknowledged);

  dodge::InputVector u;
  u << 0.05, -0.05, 0.2, 0.1;
  const PilotingCommand cmd = PilotingCommand::from_input(u, wanted);
  link.set_piloting(cmd);
  REQUIRE(wait_until([&] { return drone.last_pcmd().flag == 1; }, 1000));
  const PcmdArgs got = drone.last_pcmd();
  CHECK(got.roll == cmd.args().roll);
  CHECK(got.pitch == cmd.args().pitch);
  CHECK(got.yaw == cmd.args().yaw);
  CHECK(got.gaz == cmd.args().gaz);
  REQUIRE(wait_until([&] { return link.telemetry().has_altitude && link.telemetry().has_attitude; },
                     1000));
  CHECK(link.telemetry().altitude_m == 1.0);

  link.set_piloting(PilotingCommand::hover());
  const std::uint32_t landing = link.land();
  REQUIRE(wait_until([&] { return link.telemetry().flying_state == FlyingState::Landed; }, 2000));
  CHECK(link.command_outcome(landing) == CommandOutcome::Acknowledged);
  CHECK_FALSE(link.link_lost());
  // Pings both ways: the drone answered ours and we answered the drone's.
  REQUIRE(wait_until([&] { return link.stats().last_ping_rtt_ms >= 0; }, 2000));
  CHECK(link.stats().last_ping_rtt_ms < 100.0);
  CHECK(link.stats().pongs_sent >= 1);

  std::vector<MessageId> ids;
  for (const ReceivedCommand& c : drone.commands()) ids.push_back(c.message.id);
  for (MessageId id : {MessageId::AllSettings, MessageId::AllStates, MessageId::MaxTilt,
                       MessageId::MaxVerticalSpeed, MessageId::MaxRotationSpeed,
                       MessageId::TakeOff, MessageId::Landing}) {
    CHECK(std::count(ids.begin(), ids.end(), id) == 1);
  }
  link.disconnect();
  CHECK(drone.last_pcmd().flag == 0);  // the last PCMD the drone got is a hover
}

TEST_CASE("PCMD leaves at a steady 40 Hz") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  BebopLink link(loopback_link(drone));
  REQUIRE(link.connect(error));
  const std::uint64_t start = drone.pcmd_count();
  REQUIRE(wait_until([&] { return drone.pcmd_count() >= start + 121; }, 6000));
  link.disconnect();
  const std::vector<std::int64_t> t = drone.pcmd_arrivals_ns();
  std::vector<double> deviation_ms;
  for (std::size_t i = start + 1; i < t.size(); ++i) {
    deviation_ms.push_back(std::fabs(static_cast<double>(t[i] - t[i - 1]) * 1e-6 - 25.0));
  }
  REQUIRE(deviation_ms.size() >= 120);
  std::sort(deviation_ms.begin(), deviation_ms.end());
  const double median = deviation_ms[deviation_ms.size() / 2];
  const double p95 = deviation_ms[deviation_ms.size() * 95 / 100];
  const double mean_period = static_cast<double>(t.back() - t[start]) * 1e-6 /
                             static_cast<double>(t.size() - start - 1);
  std::printf("PCMD jitter over %zu intervals: median |dt-25ms| = %.3f ms, p95 = %.3f ms, "
              "max = %.3f ms, mean period = %.3f ms\n",
              deviation_ms.size(), median, p95, deviation_ms.back(), mean_period);
  CHECK(median <= 2.0);
  CHECK(std::fabs(mean_period - 25.0) <= 1.0);  // the absolute-time grid does not drift
}

TEST_CASE("with 30 % of datagrams dropped, every acknowledged command arrives exactly once") {
  FakeBebopConfig fc;
  fc.drop_fraction = 0.3;
  fc.seed = 42;
  FakeBebop drone(fc);
  std::string error;
  REQUIRE(drone.start(error));
  BebopLink link(loopback_link(drone));
  REQUIRE(link.connect(error));
  constexpr int kCommands = 20;
  std::map<std::uint32_t, float> value_of_ticket;
  for (int i = 0; i < kCommands; ++i) {
    const float value = 10.0f + 0.25f * static_cast<float>(i);  // tells the commands apart
    std::uint32_t ticket = 0;
    // The queue holds 16: wait for room as a caller must.
    REQUIRE(wait_until([&] { return (ticket = link.send(make_setting(MessageId::MaxTilt, value))) != 0; },
                       5000));
    value_of_ticket[ticket] = value;
  }
  const auto settled = [&] {
    for (const auto& kv : value_of_ticket) {
      if (link.command_outcome(kv.first) == CommandOutcome::Pending) return false;
    }
    return true;
  };
  REQUIRE(wait_until(settled, 20000));
  std::map<float, int> arrivals;
  for (const ReceivedCommand& c : drone.commands()) {
    if (c.message.id == MessageId::MaxTilt) ++arrivals[c.message.f[0]];
  }
  int acknowledged = 0;
  for (const auto& kv : value_of_ticket) {
    const CommandOutcome o = link.command_outcome(kv.first);
    if (o == CommandOutcome::Acknowledged) {
      ++acknowledged;
      CHECK(arrivals[kv.second] == 1);
    } else {
      CHECK(o == CommandOutcome::GaveUp);  // 6 lost round trips: reported, never silent
      CHECK(arrivals[kv.second] <= 1);
    }
  }
  const LinkStats s = link.stats();
  std::printf("30 %% drop: %d/%d acknowledged, %llu retries, %llu gave up, %llu duplicates "
              "dropped by the drone\n",
              acknowledged, kCommands, static_cast<unsigned long long>(s.retries),
              static_cast<unsigned long long>(s.gave_up),
              static_cast<unsigned long long>(drone.duplicates_dropped()));
  CHECK(s.retries > 0);
  // Each command fails only after 6 lost round trips (p = 0.51^6 = 1.8 %): 5 of 20 is far out.
  CHECK(acknowledged >= kCommands - 5);
}

TEST_CASE("link loss is reported after the configured silence") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  LinkConfig config = loopback_link(drone);
  config.link_loss_timeout_ms = 500;  // the mechanism; the 5 s figure is the [slow] case
  BebopLink link(config);
  REQUIRE(link.connect(error));
  REQUIRE(wait_until([&] { return link.telemetry().battery_percent > 0; }, 2000));
  CHECK_FALSE(link.link_lost());
  drone.set_silent(true);
  REQUIRE(wait_until([&] { return link.link_lost_since_ms() != 0; }, 3000));
  CHECK(link.link_lost());
  const std::int64_t detection = link.link_lost_since_ms() - link.telemetry().last_rx_ms;
  CHECK(detection >= 500);
  CHECK(detection <= 550);
  drone.set_silent(false);  // traffic again: the loss clears
  REQUIRE(wait_until([&] { return !link.link_lost(); }, 2000));
}

TEST_CASE("link loss is detected within 5.5 s of the last datagram", "[slow]") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  BebopLink link(loopback_link(drone));
  REQUIRE(link.connect(error));
  REQUIRE(wait_until([&] { return link.telemetry().battery_percent > 0; }, 2000));
  drone.set_silent(true);
  REQUIRE(wait_until([&] { return link.link_lost_since_ms() != 0; }, 7000));
  const std::int64_t detection = link.link_lost_since_ms() - link.telemetry().last_rx_ms;
  std::printf("link loss detected %lld ms after the last datagram\n",
              static_cast<long long>(detection));
  CHECK(detection >= 5000);
  CHECK(detection <= 5500);
}

TEST_CASE("a refused or failed handshake is a clear error") {
  std::string error;
  SECTION("status != 0") {
    FakeBebopConfig fc;
    fc.refuse_status = 3;
    FakeBebop drone(fc);
    REQUIRE(drone.start(error));
    BebopLink link(loopback_link(drone));
    CHECK_FALSE(link.connect(error));
    CHECK(error.find("refused the connection (status 3") != std::string::npos);
    CHECK_FALSE(link.connected());
    CHECK(link.take_off() == 0);
  }
  SECTION("nobody listening") {
    std::uint16_t port;
    {
      dodge::net::Fd probe = dodge::net::open_tcp_listener("127.0.0.1", 0, error);
      port = dodge::net::local_port(probe.get());
    }  // closed: connecting to it is refused
    LinkConfig c;
    c.drone_address = "127.0.0.1";
    c.bind_address = "127.0.0.1";
    c.discovery_port = port;
    c.d2c_port = 0;
    BebopLink link(c);
    CHECK_FALSE(link.connect(error));
    CHECK(error.find("discovery 127.0.0.1:") != std::string::npos);
    CHECK(error.find("refused") != std::string::npos);
  }
  SECTION("a drone that never answers") {
    dodge::net::Fd mute = dodge::net::open_tcp_listener("127.0.0.1", 0, error);
    LinkConfig c;
    c.drone_address = "127.0.0.1";
    c.bind_address = "127.0.0.1";
    c.discovery_port = dodge::net::local_port(mute.get());
    c.d2c_port = 0;
    c.handshake_timeout_ms = 300;
    BebopLink link(c);
    CHECK_FALSE(link.connect(error));
    CHECK(error.find("no complete reply within 300 ms") != std::string::npos);
  }
  SECTION("not an address") {
    LinkConfig c;
    c.drone_address = "bebop.local";
    BebopLink link(c);
    CHECK_FALSE(link.connect(error));
    CHECK(error.find("not an IPv4 address") != std::string::npos);
  }
}

TEST_CASE("malformed datagrams from the network are counted and dropped, the link carries on") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  BebopLink link(loopback_link(drone));
  REQUIRE(link.connect(error));
  REQUIRE(wait_until([&] { return link.telemetry().battery_percent == 87; }, 2000));
  const LinkStats before = link.stats();

  std::uint8_t d[64];
  // A size field that lies.
  const std::uint8_t lying[] = {2, 127, 0, 0xFF, 0xFF, 0, 0, 1, 4, 6, 0};
  drone.send_raw(lying, sizeof lying);
  // A truncated header, an unknown frame type.
  const std::uint8_t truncated[] = {2, 127, 0};
  drone.send_raw(truncated, sizeof truncated);
  const std::uint8_t bad_type[] = {7, 127, 0, 7, 0, 0, 0};
  drone.send_raw(bad_type, sizeof bad_type);
  // An unknown buffer and an unknown command.
  const std::uint8_t other[] = {1, 2, 3, 4};
  std::size_t n = encode_frame(FrameType::Data, 77, 0, other, 4, d, sizeof d);
  drone.send_raw(d, n);
  const std::uint8_t unknown_cmd[] = {9, 9, 9, 9, 1};
  n = encode_frame(FrameType::Data, buffer::kNavdata, 0, unknown_cmd, 5, d, sizeof d);
  drone.send_raw(d, n);
  // A known command with a non-finite value, and one with the wrong size.
  Message att = make_simple(MessageId::AttitudeChanged);
  att.f = {std::nanf(""), 0.0f, 0.0f};
  MessageBytes b = encode(att);
  n = encode_frame(FrameType::Data, buffer::kNavdata, 0, b.data.data(), b.size, d, sizeof d);
  drone.send_raw(d, n);
  n = encode_frame(FrameType::Data, buffer::kNavdata, 0, b.data.data(), b.size - 1, d, sizeof d);
  drone.send_raw(d, n);
  // An ack with no payload, a ping of the wrong size, an empty datagram.
  n = encode_frame(FrameType::Ack, 139, 0, nullptr, 0, d, sizeof d);
  drone.send_raw(d, n);
  n = encode_frame(FrameType::Data, buffer::kPing, 0, other, 3, d, sizeof d);
  drone.send_raw(d, n);
  drone.send_raw(d, 0);

  REQUIRE(wait_until([&] { return link.stats().datagrams_received >= before.datagrams_received + 10; },
                     2000));
  const LinkStats after = link.stats();
  CHECK(after.malformed_datagrams >= before.malformed_datagrams + 3);
  CHECK(after.unknown_buffers >= before.unknown_buffers + 1);
  CHECK(after.unknown_messages >= before.unknown_messages + 1);
  CHECK(after.malformed_messages >= before.malformed_messages + 4);
  CHECK(std::isfinite(link.telemetry().roll_rad));
  // Still working: a take-off goes through.
  link.take_off();
  CHECK(wait_until([&] { return link.telemetry().flying_state == FlyingState::Hovering; }, 2000));
}

TEST_CASE("emergency goes on the high-priority buffer") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  BebopLink link(loopback_link(drone));
  REQUIRE(link.connect(error));
  const std::uint32_t t = link.emergency();
  REQUIRE(wait_until([&] { return link.command_outcome(t) == CommandOutcome::Acknowledged; }, 2000));
  bool seen = false;
  for (const ReceivedCommand& c : drone.commands()) {
    if (c.message.id == MessageId::Emergency) seen = c.buffer_id == buffer::kHighPriority;
  }
  CHECK(seen);
}

TEST_CASE("a dry-run link connects and listens but sends no piloting command") {
  FakeBebop drone(FakeBebopConfig{});
  std::string error;
  REQUIRE(drone.start(error));
  LinkConfig c = loopback_link(drone);
  c.send_commands = false;
  BebopLink link(c);
  REQUIRE(link.connect(error));
  REQUIRE(wait_until([&] { return link.telemetry().battery_percent == 87; }, 2000));
  CHECK(link.take_off() == 0);
  CHECK(link.land() == 0);
  CHECK(link.send_settings(DroneLimits{}) == 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  link.disconnect();
  CHECK(drone.pcmd_count() == 0);
  for (const ReceivedCommand& rc : drone.commands()) {
    CHECK((rc.message.id == MessageId::AllStates || rc.message.id == MessageId::AllSettings));
  }
}
