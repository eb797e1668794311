#include "fake_bebop.hpp"

#include <sys/socket.h>

#include <cstring>

#include "bebop/discovery_json.hpp"
#include "bebop/frame.hpp"

namespace dodge::bebop {

FakeBebop::FakeBebop(FakeBebopConfig config)
    : config_(std::move(config)),
      rng_(config_.seed),
      events_(buffer::kEvents, RetryPolicy{150, -1}),
      tilt_{15, config_.max_tilt_min, config_.max_tilt_max},
      vertical_speed_{1, config_.max_vz_min, config_.max_vz_max},
      rotation_speed_{100, config_.max_rot_min, config_.max_rot_max} {}

FakeBebop::~FakeBebop() { stop(); }

bool FakeBebop::start(std::string& error) {
  tcp_ = net::open_tcp_listener(config_.address, config_.discovery_port, error);
  if (!tcp_.valid()) return false;
  udp_ = net::open_udp(config_.address, config_.c2d_port, error);
  if (!udp_.valid()) return false;
  discovery_port_ = net::local_port(tcp_.get());
  c2d_port_ = net::local_port(udp_.get());
  running_.store(true);
  discovery_thread_ = std::thread([this] { discovery_loop(); });
  udp_thread_ = std::thread([this] { udp_loop(); });
  return true;
}

void FakeBebop::stop() {
  if (!running_.exchange(false)) return;
  if (discovery_thread_.joinable()) discovery_thread_.join();
  if (udp_thread_.joinable()) udp_thread_.join();
  tcp_.reset();
  udp_.reset();
}

void FakeBebop::discovery_loop() {
  while (running_.load()) {
    if (!net::wait_readable(tcp_.get(), 20)) continue;
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    net::Fd client(::accept4(tcp_.get(), reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC));
    if (!client.valid()) continue;
    char request[kMaxDiscoveryReply];
    std::size_t got = 0;
    long d2c = -1;
    // The request has no terminator: read until it parses as one object, for at most 2 s.
    const std::int64_t deadline = net::monotonic_ms() + 2000;
    while (got < sizeof request && net::monotonic_ms() < deadline && running_.load()) {
      if (!net::wait_readable(client.get(), 20)) continue;
      const ssize_t r = ::recv(client.get(), request + got, sizeof request - got, 0);
      if (r <= 0) break;
      got += static_cast<std::size_t>(r);
      static const char* const kNames[1] = {"d2c_port"};
      bool found = false;
      if (parse_json_integers(request, got, kNames, &d2c, &found, 1) == DiscoveryError::None) {
        if (!found) d2c = -1;
        break;
      }
    }
    ++handshakes_;
    char reply[256];
    int n;
    if (config_.refuse_status != 0 || d2c < 1 || d2c > 65535) {
      n = std::snprintf(reply, sizeof reply, "{\"status\":%ld}",
                        config_.refuse_status != 0 ? config_.refuse_status : -1L);
    } else {
      n = std::snprintf(reply, sizeof reply,
                        "{\"status\":0,\"c2d_port\":%u,\"arstream_fragment_size\":65000,"
                        "\"arstream_fragment_maximum_number\":4,\"arstream_max_ack_interval\":-1,"
                        "\"c2d_update_port\":51,\"c2d_user_port\":21}",
                        static_cast<unsigned>(c2d_port_));
      std::lock_guard<std::mutex> lock(mutex_);
      controller_ = peer;
      controller_.sin_port = htons(static_cast<std::uint16_t>(d2c));
      has_controller_ = true;
      duplicates_.reset();
      const std::int64_t now = net::monotonic_ns();
      next_ping_ns_ = now;
      next_navdata_ns_ = now;
    }
    ::send(client.get(), reply, static_cast<std::size_t>(n) + 1, MSG_NOSIGNAL);  // with the NUL
  }
}

void FakeBebop::udp_loop() {
  std::uint8_t rx[kMaxDatagramSize];
  while (running_.load()) {
    if (net::wait_readable(udp_.get(), 5)) {
      for (;;) {
        const ssize_t n = ::recv(udp_.get(), rx, sizeof rx, MSG_DONTWAIT);
        if (n < 0) break;
        const std::int64_t now = net::monotonic_ns();
        if (silent_.load()) continue;
        std::lock_guard<std::mutex> lock(mutex_);
        if (config_.drop_fraction > 0 &&
            std::uniform_real_distribution<double>(0, 1)(rng_) < config_.drop_fraction) {
          continue;
        }
        handle_datagram(rx, static_cast<std::size_t>(n), now);
      }
    }
    if (silent_.load()) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    periodic(net::monotonic_ns());
  }
}

void FakeBebop::handle_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now_ns) {
  FrameReader reader(data, size);
  Frame f;
  while (reader.next(f)) {
    if (f.type == FrameType::Ack) {
      if (f.buffer_id == buffer::ack_of(buffer::kEvents) && f.payload_size == 1) {
        events_.on_ack(f.payload[0]);
      }
      continue;
    }
    if (f.buffer_id == buffer::kPing && f.payload_size == 8) {
      send_frame(static_cast<std::uint8_t>(FrameType::Data), buffer::kPong,
                 seq_.take(buffer::kPong), f.payload, f.payload_size);
      continue;
    }
    if (f.buffer_id == buffer::kPong) {
      ++pongs_received_;
      continue;
    }
    if (f.type == FrameType::DataWithAck) {
      const std::uint8_t acked = f.seq;
      const std::uint8_t ack_buffer = buffer::ack_of(f.buffer_id);
      send_frame(static_cast<std::uint8_t>(FrameType::Ack), ack_buffer, seq_.take(ack_buffer),
                 &acked, 1);
      if (!duplicates_.accept(f.buffer_id, f.seq)) {
        ++duplicates_dropped_;
        continue;
      }
    }
    Message m;
    if (decode(f.payload, f.payload_size, m) != DecodeResult::Ok) {
      ++malformed_received_;
      continue;
    }
    handle_command(m, f.buffer_id, f.seq, now_ns);
  }
  if (reader.error() != FrameError::None) ++malformed_received_;
}

void FakeBebop::handle_command(const Message& m, std::uint8_t buffer_id, std::uint8_t seq,
                               std::int64_t now_ns) {
  if (m.id == MessageId::Pcmd) {
    if (buffer_id == buffer::kNonAck) {
      pcmd_arrivals_ns_.push_back(now_ns);
      last_pcmd_ = m.pcmd;
    }
    return;
  }
  commands_.push_back(ReceivedCommand{m, buffer_id, seq, now_ns});
  switch (m.id) {
    case MessageId::TakeOff:
      if (state_ == FlyingState::Landed) {
        set_state(FlyingState::TakingOff);
        state_deadline_ns_ = now_ns + config_.take_off_ms * 1000000LL;
      }
      break;
    case MessageId::Landing:
      if (state_ == FlyingState::Hovering || state_ == FlyingState::Flying ||
          state_ == FlyingState::TakingOff) {
        set_state(FlyingState::Landing);
        state_deadline_ns_ = now_ns + config_.landing_ms * 1000000LL;
      }
      break;
    case MessageId::Emergency:
      set_state(FlyingState::Emergency);
      state_deadline_ns_ = now_ns + 100 * 1000000LL;
      break;
    case MessageId::MaxTilt:
    case MessageId::MaxVerticalSpeed:
    case MessageId::MaxRotationSpeed: {
      Setting& setting = setting_for(m.id);
      setting.current = clip(m.f[0], setting.min, setting.max);
      queue_setting_changed(m.id);
      break;
    }
    case MessageId::AllStates: send_all_states(); break;
    case MessageId::AllSettings: send_all_settings(); break;
    default: break;
  }
}

void FakeBebop::send_all_states() {
  Message flying = make_simple(MessageId::FlyingStateChanged);
  flying.flying_state = state_;
  queue_event(flying);
  Message battery = make_simple(MessageId::BatteryStateChanged);
  battery.battery_percent = static_cast<std::uint8_t>(config_.battery_percent);
  queue_event(battery);
}

FakeBebop::Setting& FakeBebop::setting_for(MessageId id) {
  if (id == MessageId::MaxTilt) return tilt_;
  if (id == MessageId::MaxVerticalSpeed) return vertical_speed_;
  return rotation_speed_;
}

void FakeBebop::queue_setting_changed(MessageId setting) {
  static constexpr MessageId kChanged[3] = {MessageId::MaxTiltChanged,
                                            MessageId::MaxVerticalSpeedChanged,
                                            MessageId::MaxRotationSpeedChanged};
  const int i = setting == MessageId::MaxTilt ? 0 : (setting == MessageId::MaxVerticalSpeed ? 1 : 2);
  const Setting& s = setting_for(setting);
  Message e = make_simple(kChanged[i]);
  e.f = {s.current, s.min, s.max};
  queue_event(e);
}

void FakeBebop::send_all_settings() {
  for (MessageId id : {MessageId::MaxTilt, MessageId::MaxVerticalSpeed, MessageId::MaxRotationSpeed}) {
    queue_setting_changed(id);
  }
}

void FakeBebop::set_state(FlyingState s) {
  state_ = s;
  Message e = make_simple(MessageId::FlyingStateChanged);
  e.flying_state = s;
  queue_event(e);
}

void FakeBebop::queue_event(const Message& m) { events_.enqueue(encode(m)); }

void FakeBebop::periodic(std::int64_t now_ns) {
  if (!has_controller_) return;
  if (state_deadline_ns_ != 0 && now_ns >= state_deadline_ns_) {
    state_deadline_ns_ = 0;
    if (state_ == FlyingState::TakingOff) set_state(FlyingState::Hovering);
    else if (state_ == FlyingState::Landing || state_ == FlyingState::Emergency)
      set_state(FlyingState::Landed);
  }
  ReliableSender::Outgoing out;
  while (events_.poll(now_ns / 1000000, seq_, out)) {
    send_frame(static_cast<std::uint8_t>(FrameType::DataWithAck), buffer::kEvents, out.seq,
               out.message->data.data(), out.message->size);
  }
  if (now_ns >= next_ping_ns_) {
    std::uint8_t payload[8];
    put_u32(payload, static_cast<std::uint32_t>(now_ns / 1000000000LL));
    put_u32(payload + 4, static_cast<std::uint32_t>(now_ns % 1000000000LL));
    send_frame(static_cast<std::uint8_t>(FrameType::Data), buffer::kPing,
               seq_.take(buffer::kPing), payload, 8);
    next_ping_ns_ = now_ns + config_.ping_period_ms * 1000000LL;
  }
  if (now_ns >= next_navdata_ns_) {
    // Attitude, speed and altitude in one datagram, as the drone packs its navdata.
    altitude_m_ = is_airborne(state_) ? 1.0 : 0.0;
    std::uint8_t dgram[kMaxDatagramSize];
    std::size_t n = 0;
    Message att = make_simple(MessageId::AttitudeChanged);
    att.f = {0.01f * last_pcmd_.roll, 0.01f * last_pcmd_.pitch, 0.0f};
    Message speed = make_simple(MessageId::SpeedChanged);
    speed.f = {0.0f, 0.0f, 0.0f};
    Message alt = make_simple(MessageId::AltitudeChanged);
    alt.altitude_m = altitude_m_;
    for (const Message* m : {&att, &speed, &alt}) {
      const MessageBytes b = encode(*m);
      n += encode_frame(FrameType::Data, buffer::kNavdata, seq_.take(buffer::kNavdata),
                        b.data.data(), b.size, dgram + n, sizeof dgram - n);
    }
    send_datagram(dgram, n);
    next_navdata_ns_ = now_ns + config_.navdata_period_ms * 1000000LL;
  }
}

void FakeBebop::send_frame(std::uint8_t type, std::uint8_t buffer_id, std::uint8_t seq,
                           const std::uint8_t* payload, std::size_t size) {
  std::uint8_t out[kMaxDatagramSize];
  const std::size_t n = encode_frame(static_cast<FrameType>(type), buffer_id, seq, payload, size,
                                     out, sizeof out);
  send_datagram(out, n);
}

void FakeBebop::send_datagram(const std::uint8_t* data, std::size_t size) {
  if (!has_controller_ || size == 0) return;
  if (config_.drop_fraction > 0 &&
      std::uniform_real_distribution<double>(0, 1)(rng_) < config_.drop_fraction) {
    return;
  }
  ::sendto(udp_.get(), data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&controller_),
           sizeof controller_);
}

void FakeBebop::send_raw(const std::uint8_t* data, std::size_t size) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_controller_) return;
  ::sendto(udp_.get(), data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&controller_),
           sizeof controller_);
}

std::vector<ReceivedCommand> FakeBebop::commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_;
}
std::vector<std::int64_t> FakeBebop::pcmd_arrivals_ns() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pcmd_arrivals_ns_;
}
PcmdArgs FakeBebop::last_pcmd() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_pcmd_;
}
std::uint64_t FakeBebop::pcmd_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pcmd_arrivals_ns_.size();
}
FlyingState FakeBebop::flying_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}
std::uint64_t FakeBebop::duplicates_dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return duplicates_dropped_;
}
std::uint64_t FakeBebop::pongs_received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pongs_received_;
}
std::uint64_t FakeBebop::malformed_received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return malformed_received_;
}

}  // namespace dodge::bebop
