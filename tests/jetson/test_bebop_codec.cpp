// Byte-exact encode/decode of every command of BEBOP_PROTOCOL.md, frames, multi-frame
// datagrams, sequence wrap-around, the ack/retry buffers and malformed input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "bebop/ack_buffers.hpp"
#include "bebop/commands.hpp"
#include "bebop/discovery_json.hpp"
#include "bebop/frame.hpp"
#include "bebop/piloting_command.hpp"

using namespace dodge::bebop;
using Bytes = std::vector<std::uint8_t>;

namespace {

Bytes bytes_of(const MessageBytes& m) { return Bytes(m.data.begin(), m.data.begin() + m.size); }

Bytes le_float(float f) {
  std::uint8_t b[4];
  std::memcpy(b, &f, 4);  // the test machines are little-endian, like the drone
  return Bytes(b, b + 4);
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

void require_round_trip(const Message& m, const Bytes& expected, std::uint8_t expected_buffer) {
  const MessageBytes enc = encode(m);
  CHECK(bytes_of(enc) == expected);
  CHECK(buffer_of(m.id) == expected_buffer);
  Message back;
  REQUIRE(decode(expected.data(), expected.size(), back) == DecodeResult::Ok);
  CHECK(back.id == m.id);
  CHECK(bytes_of(encode(back)) == expected);
}

}  // namespace

TEST_CASE("the 20-byte PCMD frame of the protocol file is encoded byte for byte") {
  PcmdArgs a;
  a.flag = 1;
  a.roll = -10;
  a.pitch = 25;
  a.yaw = -100;
  a.gaz = 100;
  const MessageBytes payload = encode(make_pcmd(a));
  std::uint8_t frame[64];
  const std::size_t n = encode_frame(FrameType::Data, buffer::kNonAck, 0x2A, payload.data.data(),
                                     payload.size, frame, sizeof frame);
  const Bytes expected = {0x02, 0x0A, 0x2A, 0x14, 0x00, 0x00, 0x00, 0x01, 0x00, 0x02,
                          0x00, 0x01, 0xF6, 0x19, 0x9C, 0x64, 0x00, 0x00, 0x00, 0x00};
  REQUIRE(n == 20);
  CHECK(Bytes(frame, frame + n) == expected);

  FrameReader reader(frame, n);
  Frame f;
  REQUIRE(reader.next(f));
  CHECK(f.type == FrameType::Data);
  CHECK(f.buffer_id == 10);
  CHECK(f.seq == 0x2A);
  Message m;
  REQUIRE(decode(f.payload, f.payload_size, m) == DecodeResult::Ok);
  CHECK(m.id == MessageId::Pcmd);
  CHECK(m.pcmd.flag == 1);
  CHECK(m.pcmd.roll == -10);
  CHECK(m.pcmd.pitch == 25);
  CHECK(m.pcmd.yaw == -100);
  CHECK(m.pcmd.gaz == 100);
  CHECK_FALSE(reader.next(f));
  CHECK(reader.error() == FrameError::None);
}

TEST_CASE("every command of the protocol table encodes and decodes byte for byte") {
  SECTION("piloting commands without arguments") {
    require_round_trip(make_simple(MessageId::TakeOff), {1, 0, 1, 0}, 11);
    require_round_trip(make_simple(MessageId::Landing), {1, 0, 3, 0}, 11);
    require_round_trip(make_simple(MessageId::Emergency), {1, 0, 4, 0}, 12);
    require_round_trip(make_simple(MessageId::AllStates), {0, 4, 0, 0}, 11);
    require_round_trip(make_simple(MessageId::AllSettings), {0, 2, 0, 0}, 11);
  }
  SECTION("PCMD with a timestamp") {
    PcmdArgs a;
    a.flag = 0;
    a.roll = 100;
    a.pitch = -100;
    a.yaw = 1;
    a.gaz = -1;
    a.timestamp_and_seq = 0x04030201u;
    require_round_trip(make_pcmd(a), {1, 0, 2, 0, 0, 0x64, 0x9C, 0x01, 0xFF, 1, 2, 3, 4}, 10);
  }
  SECTION("settings: one float each") {
    require_round_trip(make_setting(MessageId::MaxTilt, 12.0f),
                       cat({{1, 2, 1, 0}, le_float(12.0f)}), 11);
    require_round_trip(make_setting(MessageId::MaxVerticalSpeed, 1.0f),
                       cat({{1, 11, 0, 0}, le_float(1.0f)}), 11);
    require_round_trip(make_setting(MessageId::MaxRotationSpeed, 90.0f),
                       cat({{1, 11, 1, 0}, le_float(90.0f)}), 11);
    CHECK(le_float(12.0f) == Bytes{0x00, 0x00, 0x40, 0x41});
  }
  SECTION("events from the drone") {
    Message fs = make_simple(MessageId::FlyingStateChanged);
    fs.flying_state = FlyingState::Hovering;
    require_round_trip(fs, {1, 4, 1, 0, 2, 0, 0, 0}, 126);

    Message speed = make_simple(MessageId::SpeedChanged);
    speed.f = {0.5f, -1.0f, 2.0f};
    require_round_trip(speed, cat({{1, 4, 5, 0}, le_float(0.5f), le_float(-1.0f), le_float(2.0f)}),
                       127);

    Message att = make_simple(MessageId::AttitudeChanged);
    att.f = {0.1f, -0.2f, 3.0f};
    require_round_trip(att, cat({{1, 4, 6, 0}, le_float(0.1f), le_float(-0.2f), le_float(3.0f)}),
                       127);

    Message alt = make_simple(MessageId::AltitudeChanged);
    alt.altitude_m = 1.5;  // 0x3FF8000000000000
    require_round_trip(alt, {1, 4, 8, 0, 0, 0, 0, 0, 0, 0, 0xF8, 0x3F}, 127);

    Message tilt = make_simple(MessageId::MaxTiltChanged);
    tilt.f = {12.0f, 5.0f, 30.0f};
    require_round_trip(tilt, cat({{1, 6, 1, 0}, le_float(12.0f), le_float(5.0f), le_float(30.0f)}),
                       126);

    Message vz = make_simple(MessageId::MaxVerticalSpeedChanged);
    vz.f = {1.0f, 0.5f, 2.5f};
    require_round_trip(vz, cat({{1, 12, 0, 0}, le_float(1.0f), le_float(0.5f), le_float(2.5f)}),
                       126);

    Message rot = make_simple(MessageId::MaxRotationSpeedChanged);
    rot.f = {90.0f, 10.0f, 200.0f};
    require_round_trip(rot, cat({{1, 12, 1, 0}, le_float(90.0f), le_float(10.0f), le_float(200.0f)}),
                       126);

    Message battery = make_simple(MessageId::BatteryStateChanged);
    battery.battery_percent = 87;
    require_round_trip(battery, {0, 5, 1, 0, 87}, 126);
  }
}

TEST_CASE("decoded values come back as they were sent") {
  Message m;
  const Bytes alt = {1, 4, 8, 0, 0, 0, 0, 0, 0, 0, 0xF8, 0x3F};
  REQUIRE(decode(alt.data(), alt.size(), m) == DecodeResult::Ok);
  CHECK(m.altitude_m == 1.5);
  const Bytes tilt = cat({{1, 6, 1, 0}, le_float(12.5f), le_float(5.0f), le_float(30.0f)});
  REQUIRE(decode(tilt.data(), tilt.size(), m) == DecodeResult::Ok);
  CHECK(m.f[0] == 12.5f);
  CHECK(m.f[1] == 5.0f);
  CHECK(m.f[2] == 30.0f);
  const Bytes fs = {1, 4, 1, 0, 8, 0, 0, 0};
  REQUIRE(decode(fs.data(), fs.size(), m) == DecodeResult::Ok);
  CHECK(m.flying_state == FlyingState::EmergencyLanding);
}

TEST_CASE("malformed and unknown commands are told apart and rejected") {
  Message m;
  const Bytes too_short = {1, 0};
  CHECK(decode(too_short.data(), too_short.size(), m) == DecodeResult::Malformed);
  CHECK(decode(nullptr, 0, m) == DecodeResult::Malformed);
  const Bytes unknown = {1, 4, 99, 0, 1, 2, 3};
  CHECK(decode(unknown.data(), unknown.size(), m) == DecodeResult::Unknown);
  const Bytes short_args = {1, 4, 6, 0, 1, 2, 3};  // attitude needs 12 bytes of arguments
  CHECK(decode(short_args.data(), short_args.size(), m) == DecodeResult::Malformed);
  const Bytes long_args = {1, 0, 1, 0, 0};  // take-off has none
  CHECK(decode(long_args.data(), long_args.size(), m) == DecodeResult::Malformed);
  const Bytes bad_enum = {1, 4, 1, 0, 9, 0, 0, 0};
  CHECK(decode(bad_enum.data(), bad_enum.size(), m) == DecodeResult::Malformed);
}

TEST_CASE("one datagram carries several frames back to back") {
  std::uint8_t dgram[256];
  std::size_t n = 0;
  const MessageBytes a = encode(make_simple(MessageId::TakeOff));
  const MessageBytes b = encode(make_setting(MessageId::MaxTilt, 10.0f));
  const std::uint8_t ack_seq = 7;
  n += encode_frame(FrameType::DataWithAck, 11, 1, a.data.data(), a.size, dgram + n, sizeof dgram - n);
  n += encode_frame(FrameType::Ack, 254, 3, &ack_seq, 1, dgram + n, sizeof dgram - n);
  n += encode_frame(FrameType::DataWithAck, 11, 2, b.data.data(), b.size, dgram + n, sizeof dgram - n);
  REQUIRE(n == 11 + 8 + 15);

  FrameReader reader(dgram, n);
  Frame f;
  REQUIRE(reader.next(f));
  CHECK((f.type == FrameType::DataWithAck && f.seq == 1 && f.payload_size == 4));
  REQUIRE(reader.next(f));
  CHECK((f.type == FrameType::Ack && f.buffer_id == 254 && f.payload_size == 1 && f.payload[0] == 7));
  REQUIRE(reader.next(f));
  Message m;
  REQUIRE(decode(f.payload, f.payload_size, m) == DecodeResult::Ok);
  CHECK((m.id == MessageId::MaxTilt && m.f[0] == 10.0f));
  CHECK_FALSE(reader.next(f));
  CHECK(reader.error() == FrameError::None);
}

TEST_CASE("a datagram with a lying frame keeps the frames before it and stops") {
  std::uint8_t dgram[64];
  const MessageBytes a = encode(make_simple(MessageId::TakeOff));
  std::size_t n = encode_frame(FrameType::Data, 10, 0, a.data.data(), a.size, dgram, sizeof dgram);
  Frame f;
  SECTION("size field past the end") {
    const std::size_t m = encode_frame(FrameType::Data, 10, 1, a.data.data(), a.size, dgram + n, 64 - n);
    dgram[n + 3] = 200;
    FrameReader r(dgram, n + m);
    CHECK(r.next(f));
    CHECK_FALSE(r.next(f));
    CHECK(r.error() == FrameError::SizeTooLarge);
  }
  SECTION("size field smaller than the header") {
    encode_frame(FrameType::Data, 10, 1, a.data.data(), a.size, dgram + n, 64 - n);
    dgram[n + 3] = 3;
    FrameReader r(dgram, n + 11);
    CHECK(r.next(f));
    CHECK_FALSE(r.next(f));
    CHECK(r.error() == FrameError::SizeTooSmall);
  }
  SECTION("truncated header") {
    FrameReader r(dgram, n + 4);
    CHECK(r.next(f));
    CHECK_FALSE(r.next(f));
    CHECK(r.error() == FrameError::TruncatedHeader);
  }
  SECTION("unknown frame type") {
    dgram[0] = 9;
    FrameReader r(dgram, n);
    CHECK_FALSE(r.next(f));
    CHECK(r.error() == FrameError::UnknownType);
  }
  SECTION("a huge size field does not overflow") {
    dgram[3] = dgram[4] = dgram[5] = dgram[6] = 0xFF;
    FrameReader r(dgram, n);
    CHECK_FALSE(r.next(f));
    CHECK(r.error() == FrameError::SizeTooLarge);
  }
  SECTION("a frame that does not fit is not written") {
    std::uint8_t small[8];
    CHECK(encode_frame(FrameType::Data, 10, 0, a.data.data(), a.size, small, sizeof small) == 0);
  }
}

TEST_CASE("sequence numbers are per buffer and wrap from 255 to 0") {
  SequenceCounters seq;
  seq.set(11, 254);
  CHECK(seq.take(11) == 254);
  CHECK(seq.take(11) == 255);
  CHECK(seq.take(11) == 0);
  CHECK(seq.take(11) == 1);
  CHECK(seq.take(10) == 0);  // independent of buffer 11

  // A stop-and-wait sender keeps working across the wrap.
  ReliableSender sender(11, RetryPolicy{150, 5});
  SequenceCounters c;
  c.set(11, 253);
  std::vector<int> sent;
  for (int i = 0; i < 6; ++i) {
    REQUIRE(sender.enqueue(encode(make_simple(MessageId::TakeOff))) != 0);
    ReliableSender::Outgoing out;
    REQUIRE(sender.poll(i * 10, c, out));
    sent.push_back(out.seq);
    REQUIRE(sender.on_ack(out.seq));
  }
  CHECK(sent == std::vector<int>{253, 254, 255, 0, 1, 2});

  // The receiver's filter accepts the wrapped sequence and drops a repeat.
  DuplicateFilter filter;
  CHECK(filter.accept(126, 255));
  CHECK_FALSE(filter.accept(126, 255));
  CHECK(filter.accept(126, 0));
  CHECK_FALSE(filter.accept(126, 0));
  CHECK(filter.accept(126, 1));
  CHECK(filter.accept(127, 1));  // per buffer
}

TEST_CASE("an acknowledged command is retried every 150 ms, 5 times, with the same seq") {
  ReliableSender sender(11, RetryPolicy{150, 5});
  SequenceCounters c;
  const std::uint32_t first = sender.enqueue(encode(make_simple(MessageId::TakeOff)));
  const std::uint32_t second = sender.enqueue(encode(make_simple(MessageId::Landing)));
  ReliableSender::Outgoing out;
  REQUIRE(sender.poll(0, c, out));
  CHECK_FALSE(out.is_retry);
  const std::uint8_t seq = out.seq;
  CHECK_FALSE(sender.poll(149, c, out));  // stop-and-wait: the second waits
  for (int retry = 1; retry <= 5; ++retry) {
    REQUIRE(sender.poll(150 * retry, c, out));
    CHECK(out.is_retry);
    CHECK(out.seq == seq);
  }
  CHECK(sender.outcome(first) == CommandOutcome::Pending);
  // The sixth timeout gives up on the first and sends the second at once.
  REQUIRE(sender.poll(900, c, out));
  CHECK(sender.outcome(first) == CommandOutcome::GaveUp);
  CHECK_FALSE(out.is_retry);
  CHECK(out.seq == static_cast<std::uint8_t>(seq + 1));
  CHECK_FALSE(sender.on_ack(seq));  // a late ack of the abandoned frame is ignored
  CHECK(sender.on_ack(out.seq));
  CHECK(sender.outcome(second) == CommandOutcome::Acknowledged);
  CHECK(sender.gave_up_count() == 1);
  CHECK(sender.acknowledged_count() == 1);
  CHECK(sender.retry_count() == 5);
}

TEST_CASE("the high-priority buffer retries until acknowledged and the queue is bounded") {
  ReliableSender sender(12, RetryPolicy{150, -1}, 2, 2);
  SequenceCounters c;
  const std::uint32_t t = sender.enqueue(encode(make_simple(MessageId::Emergency)));
  CHECK(t % 2 == 0);
  ReliableSender::Outgoing out;
  REQUIRE(sender.poll(0, c, out));
  for (int i = 1; i <= 100; ++i) REQUIRE(sender.poll(150 * i, c, out));
  CHECK(sender.outcome(t) == CommandOutcome::Pending);
  CHECK(sender.on_ack(out.seq));
  CHECK(sender.outcome(t) == CommandOutcome::Acknowledged);

  for (int i = 0; i < ReliableSender::kQueueCapacity; ++i) {
    CHECK(sender.enqueue(encode(make_simple(MessageId::Emergency))) != 0);
  }
  CHECK(sender.enqueue(encode(make_simple(MessageId::Emergency))) == 0);
  sender.clear();
  CHECK(sender.queued() == 0);
}

TEST_CASE("u maps to PCMD percentages with the drone's signs, clipped by construction") {
  const DroneLimits limits{12.0, 1.0, 90.0};
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  dodge::InputVector u;
  SECTION("section 4 of the protocol file") {
    u << 6.0 * kDeg, -3.0 * kDeg, 0.5, 45.0 * kDeg;
    const PcmdArgs a = PilotingCommand::from_input(u, limits).args();
    CHECK(a.flag == 1);
    CHECK(a.roll == 50);    // phi_c > 0: right side down = +roll
    CHECK(a.pitch == -25);  // theta_c < 0: nose up = -pitch
    CHECK(a.gaz == 50);
    CHECK(a.yaw == -50);    // counter-clockwise psi rate = -yaw%
  }
  SECTION("out-of-bound inputs are clipped to +-100") {
    u << 40.0 * kDeg, -40.0 * kDeg, 7.0, -1e300;
    const PcmdArgs a = PilotingCommand::from_input(u, limits).args();
    CHECK(a.roll == 100);
    CHECK(a.pitch == -100);
    CHECK(a.gaz == 100);
    CHECK(a.yaw == 100);
  }
  SECTION("non-finite input or limits give hover") {
    u << std::nan(""), 0, 0, 0;
    CHECK(PilotingCommand::from_input(u, limits).is_hover());
    u << 0.1, 0, 0, 0;
    CHECK(PilotingCommand::from_input(u, DroneLimits{0.0, 1.0, 90.0}).is_hover());
    CHECK(PilotingCommand::from_input(u, DroneLimits{12.0, std::nan(""), 90.0}).is_hover());
  }
  SECTION("rounding") {
    CHECK(to_percent(0.126, 1.0) == 13);
    CHECK(to_percent(-0.125, 1.0) == -13);
    CHECK(to_percent(1e308, 1e-308) == 100);
  }
}

TEST_CASE("the discovery request and reply") {
  char buf[256];
  const std::size_t n = write_discovery_request("dodge", 43210, buf, sizeof buf);
  CHECK(std::string(buf, n) ==
        R"({"controller_type":"computer","controller_name":"dodge","d2c_port":43210})");
  CHECK(write_discovery_request("bad\"name", 1, buf, sizeof buf) == 0);
  CHECK(write_discovery_request("dodge", 1, buf, 10) == 0);

  DiscoveryReply r;
  const std::string ok =
      std::string(R"({"status":0,"c2d_port":54321,"arstream_fragment_size":65000,)"
                  R"("arstream_fragment_maximum_number":4,"arstream_max_ack_interval":-1,)"
                  R"("c2d_update_port":51,"c2d_user_port":21})") + '\0';
  REQUIRE(parse_discovery_reply(ok.data(), ok.size(), r) == DiscoveryError::None);
  CHECK(r.status == 0);
  CHECK(r.c2d_port == 54321);

  const std::string refused = R"( {"status": -1, "extra": [1, {"a": "b\"c"}], "x": null} )";
  REQUIRE(parse_discovery_reply(refused.data(), refused.size(), r) == DiscoveryError::None);
  CHECK(r.status == -1);

  const auto err = [](const std::string& s) {
    DiscoveryReply reply;
    return parse_discovery_reply(s.data(), s.size(), reply);
  };
  CHECK(err("") == DiscoveryError::NotJson);
  CHECK(err("garbage") == DiscoveryError::NotJson);
  CHECK(err(R"({"status":0,"c2d_port":54321)") == DiscoveryError::NotJson);  // truncated
  CHECK(err(R"({"status":0,"c2d_port":54321} trailing)") == DiscoveryError::NotJson);
  CHECK(err(R"({"status":0,,})") == DiscoveryError::NotJson);
  CHECK(err(R"({"status":"0","c2d_port":1})") == DiscoveryError::MissingStatus);
  CHECK(err(R"({"c2d_port":54321})") == DiscoveryError::MissingStatus);
  CHECK(err(R"({"status":0})") == DiscoveryError::BadPort);
  CHECK(err(R"({"status":0,"c2d_port":70000})") == DiscoveryError::BadPort);
  CHECK(err(R"({"status":0,"c2d_port":54321.5})") == DiscoveryError::BadPort);
  CHECK(err(std::string(50, '[')) == DiscoveryError::NotJson);
  CHECK(err("{\"a\":" + std::string(20, '[') + std::string(20, ']') + "}") ==
        DiscoveryError::TooDeep);
  CHECK(err(std::string(5000, ' ')) == DiscoveryError::NotJson);  // longer than any reply
}
