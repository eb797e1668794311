#include "link.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "discovery_json.hpp"

namespace dodge::bebop {
namespace {

std::uint64_t pack(const PcmdArgs& a) {
  return static_cast<std::uint64_t>(a.flag) |
         static_cast<std::uint64_t>(static_cast<std::uint8_t>(a.roll)) << 8 |
         static_cast<std::uint64_t>(static_cast<std::uint8_t>(a.pitch)) << 16 |
         static_cast<std::uint64_t>(static_cast<std::uint8_t>(a.yaw)) << 24 |
         static_cast<std::uint64_t>(static_cast<std::uint8_t>(a.gaz)) << 32;
}

PcmdArgs unpack(std::uint64_t v) {
  PcmdArgs a;
  a.flag = static_cast<std::uint8_t>(v);
  a.roll = static_cast<std::int8_t>(static_cast<std::uint8_t>(v >> 8));
  a.pitch = static_cast<std::int8_t>(static_cast<std::uint8_t>(v >> 16));
  a.yaw = static_cast<std::int8_t>(static_cast<std::uint8_t>(v >> 24));
  a.gaz = static_cast<std::int8_t>(static_cast<std::uint8_t>(v >> 32));
  return a;
}

bool close_to(double a, double b) { return std::fabs(a - b) <= 0.005 * std::fabs(b) + 1e-6; }

bool finite3(const std::array<float, 3>& f) {
  return std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2]);
}

constexpr int kReceivePollMs = 10;

}  // namespace

BebopLink::BebopLink(LinkConfig config)
    : config_(std::move(config)),
      ack_sender_(buffer::kAck, config_.ack_policy, 1, 2),
      high_priority_sender_(buffer::kHighPriority, config_.high_priority_policy, 2, 2) {}

BebopLink::~BebopLink() { disconnect(); }

bool BebopLink::connect(std::string& error) {
  if (running_.load()) return true;
  if (!net::parse_ipv4(config_.drone_address, config_.discovery_port, drone_addr_)) {
    error = "drone address '" + config_.drone_address + "' is not an IPv4 address";
    return false;
  }
  // The d2c socket exists before the handshake: its port goes into the request.
  std::string why;
  udp_ = net::open_udp(config_.bind_address, config_.d2c_port, why);
  if (!udp_.valid()) {
    error = "cannot open the d2c UDP socket: " + why;
    return false;
  }
  d2c_port_ = net::local_port(udp_.get());
  if (!handshake(error)) {
    udp_.reset();
    return false;
  }
  drone_addr_.sin_port = htons(c2d_port_);
  const std::int64_t now = net::monotonic_ms();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    telemetry_ = Telemetry{};
    telemetry_.last_rx_ms = now;  // the handshake was traffic
    next_ping_ms_ = now;
  }
  lost_since_ms_.store(0);
  piloting_.store(pack(PilotingCommand::hover().args()));
  running_.store(true);
  receiver_ = std::thread([this] { receive_loop(); });
  if (config_.send_commands) pcmd_ = std::thread([this] { pcmd_loop(); });
  // Ask for the drone's full state so flying state, battery and settings arrive now.
  enqueue(make_simple(MessageId::AllSettings));
  enqueue(make_simple(MessageId::AllStates));
  return true;
}

bool BebopLink::handshake(std::string& error) {
  const std::string where = "discovery " + net::to_string(drone_addr_);
  std::string why;
  net::Fd tcp = net::tcp_connect(drone_addr_, config_.handshake_timeout_ms, why);
  if (!tcp.valid()) {
    error = where + ": " + why;
    return false;
  }
  char request[256];
  const std::size_t n =
      write_discovery_request(config_.controller_name.c_str(), d2c_port_, request, sizeof request);
  if (n == 0) {
    error = where + ": controller name '" + config_.controller_name + "' cannot go in the request";
    return false;
  }
  if (::send(tcp.get(), request, n, MSG_NOSIGNAL) != static_cast<ssize_t>(n)) {
    error = where + ": send failed: " + std::strerror(errno);
    return false;
  }
  // Read until the NUL that ends the reply, within the handshake timeout.
  char reply[kMaxDiscoveryReply];
  std::size_t got = 0;
  const std::int64_t deadline = net::monotonic_ms() + config_.handshake_timeout_ms;
  while (got < sizeof reply && std::memchr(reply, '\0', got) == nullptr) {
    const std::int64_t left = deadline - net::monotonic_ms();
    if (left <= 0 || !net::wait_readable(tcp.get(), static_cast<int>(left))) {
      error = where + ": no complete reply within " +
              std::to_string(config_.handshake_timeout_ms) + " ms";
      return false;
    }
    const ssize_t r = ::recv(tcp.get(), reply + got, sizeof reply - got, 0);
    if (r <= 0) {
      if (got > 0) break;  // closed after an unterminated reply: parse what came
      error = where + ": drone closed the connection without a reply";
      return false;
    }
    got += static_cast<std::size_t>(r);
  }
  DiscoveryReply parsed;
  const DiscoveryError e = parse_discovery_reply(reply, got, parsed);
  if (e != DiscoveryError::None) {
    error = where + ": malformed reply: " + to_string(e);
    return false;
  }
  if (parsed.status != 0) {
    error = where + ": drone refused the connection (status " + std::to_string(parsed.status) +
            "; is another controller connected?)";
    return false;
  }
  c2d_port_ = static_cast<std::uint16_t>(parsed.c2d_port);
  return true;
}

void BebopLink::disconnect() {
  if (!running_.exchange(false)) return;
  if (pcmd_.joinable()) pcmd_.join();
  if (receiver_.joinable()) receiver_.join();
  if (config_.send_commands) {
    // The drone keeps flying the last PCMD: leave it a hover.
    std::lock_guard<std::mutex> lock(mutex_);
    const MessageBytes m = encode(make_pcmd(PilotingCommand::hover().args()));
    send_frame_locked(FrameType::Data, buffer::kNonAck, seq_.take(buffer::kNonAck), m.data.data(),
                      m.size);
  }
  udp_.reset();
}

std::uint32_t BebopLink::enqueue(const Message& message) {
  if (!running_.load()) return 0;
  const std::uint8_t b = buffer_of(message.id);
  std::lock_guard<std::mutex> lock(mutex_);
  if (b == buffer::kAck) return ack_sender_.enqueue(encode(message));
  if (b == buffer::kHighPriority) return high_priority_sender_.enqueue(encode(message));
  return 0;
}

std::uint32_t BebopLink::send(const Message& message) {
  const bool query = message.id == MessageId::AllStates || message.id == MessageId::AllSettings;
  if (!config_.send_commands && !query) return 0;
  return enqueue(message);
}

std::uint32_t BebopLink::send_settings(const DroneLimits& limits) {
  if (!valid(limits)) return 0;
  if (send(make_setting(MessageId::MaxTilt, static_cast<float>(limits.max_tilt_deg))) == 0 ||
      send(make_setting(MessageId::MaxVerticalSpeed,
                        static_cast<float>(limits.max_vertical_speed_mps))) == 0) {
    return 0;
  }
  return send(make_setting(MessageId::MaxRotationSpeed,
                           static_cast<float>(limits.max_rotation_speed_deg_s)));
}

std::uint32_t BebopLink::take_off() { return send(make_simple(MessageId::TakeOff)); }
std::uint32_t BebopLink::land() { return send(make_simple(MessageId::Landing)); }
std::uint32_t BebopLink::emergency() { return send(make_simple(MessageId::Emergency)); }

CommandOutcome BebopLink::command_outcome(std::uint32_t ticket) const {
  std::lock_guard<std::mutex> lock(mutex_);
  // Odd tickets belong to buffer 11, even ones to buffer 12.
  return (ticket % 2 == 1) ? ack_sender_.outcome(ticket) : high_priority_sender_.outcome(ticket);
}

bool BebopLink::settings_confirmed(const DroneLimits& wanted) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Telemetry& t = telemetry_;
  return t.has_max_tilt && t.has_max_vertical_speed && t.has_max_rotation_speed &&
         close_to(t.limits.max_tilt_deg, wanted.max_tilt_deg) &&
         close_to(t.limits.max_vertical_speed_mps, wanted.max_vertical_speed_mps) &&
         close_to(t.limits.max_rotation_speed_deg_s, wanted.max_rotation_speed_deg_s);
}

void BebopLink::set_piloting(const PilotingCommand& command) {
  piloting_.store(pack(command.args()));
}

Telemetry BebopLink::telemetry() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return telemetry_;
}

LinkStats BebopLink::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LinkStats s = stats_;
  s.retries = ack_sender_.retry_count() + high_priority_sender_.retry_count();
  s.gave_up = ack_sender_.gave_up_count() + high_priority_sender_.gave_up_count();
  return s;
}

bool BebopLink::link_lost() const {
  if (!running_.load()) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  return net::monotonic_ms() - telemetry_.last_rx_ms > config_.link_loss_timeout_ms;
}

void BebopLink::send_frame_locked(FrameType type, std::uint8_t buffer_id, std::uint8_t seq,
                                  const std::uint8_t* payload, std::size_t size) {
  const std::size_t n = encode_frame(type, buffer_id, seq, payload, size, tx_, sizeof tx_);
  if (n == 0 || ::sendto(udp_.get(), tx_, n, MSG_DONTWAIT,
                         reinterpret_cast<const sockaddr*>(&drone_addr_),
                         sizeof drone_addr_) != static_cast<ssize_t>(n)) {
    ++stats_.send_errors;
  }
}

void BebopLink::receive_loop() {
  std::uint8_t rx[kMaxDatagramSize];
  while (running_.load()) {
    if (net::wait_readable(udp_.get(), kReceivePollMs)) {
      // Drain what is there; recv never blocks here.
      for (;;) {
        const ssize_t n = ::recv(udp_.get(), rx, sizeof rx, MSG_DONTWAIT);
        if (n < 0) break;
        handle_datagram(rx, static_cast<std::size_t>(n), net::monotonic_ms());
      }
    }
    const std::int64_t now = net::monotonic_ms();
    service_senders(now);
    std::lock_guard<std::mutex> lock(mutex_);
    const bool lost = now - telemetry_.last_rx_ms > config_.link_loss_timeout_ms;
    if (lost && lost_since_ms_.load() == 0) lost_since_ms_.store(now);
    if (!lost) lost_since_ms_.store(0);
  }
}

void BebopLink::handle_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.datagrams_received;
  telemetry_.last_rx_ms = now_ms;
  FrameReader reader(data, size);
  Frame frame;
  while (reader.next(frame)) {
    ++stats_.frames_received;
    handle_frame(frame);
  }
  if (reader.error() != FrameError::None) ++stats_.malformed_datagrams;
}

void BebopLink::handle_frame(const Frame& f) {
  if (f.type == FrameType::Ack) {
    if (f.payload_size != 1) {
      ++stats_.malformed_messages;
      return;
    }
    if (f.buffer_id == buffer::ack_of(buffer::kAck)) ack_sender_.on_ack(f.payload[0]);
    else if (f.buffer_id == buffer::ack_of(buffer::kHighPriority))
      high_priority_sender_.on_ack(f.payload[0]);
    else ++stats_.unknown_buffers;
    return;
  }
  if (f.type == FrameType::DataWithAck) {
    // Acknowledge every copy: our previous ack may have been lost.
    const std::uint8_t acked = f.seq;
    const std::uint8_t ack_buffer = buffer::ack_of(f.buffer_id);
    send_frame_locked(FrameType::Ack, ack_buffer, seq_.take(ack_buffer), &acked, 1);
    ++stats_.acks_sent;
    if (!duplicates_.accept(f.buffer_id, f.seq)) {
      ++stats_.duplicates_dropped;
      return;
    }
  }
  switch (f.buffer_id) {
    case buffer::kPing:
      if (f.payload_size != 8) {
        ++stats_.malformed_messages;
        return;
      }
      send_frame_locked(FrameType::Data, buffer::kPong, seq_.take(buffer::kPong), f.payload,
                        f.payload_size);
      ++stats_.pongs_sent;
      return;
    case buffer::kPong: {
      if (f.payload_size != 8) {
        ++stats_.malformed_messages;
        return;
      }
      // Our ping carried monotonic seconds and nanoseconds.
      const std::int64_t sent_ns = static_cast<std::int64_t>(get_u32(f.payload)) * 1000000000LL +
                                   get_u32(f.payload + 4);
      const std::int64_t rtt_ns = net::monotonic_ns() - sent_ns;
      if (rtt_ns >= 0 && rtt_ns < 10000000000LL) {
        stats_.last_ping_rtt_ms = static_cast<double>(rtt_ns) * 1e-6;
      }
      return;
    }
    case buffer::kNavdata:
    case buffer::kEvents: {
      Message m;
      const DecodeResult r = decode(f.payload, f.payload_size, m);
      if (r == DecodeResult::Ok) handle_message(m);
      else if (r == DecodeResult::Unknown) ++stats_.unknown_messages;
      else ++stats_.malformed_messages;
      return;
    }
    case buffer::kLowPriority: return;  // video: dodge does not use it
    default: ++stats_.unknown_buffers; return;
  }
}

void BebopLink::handle_message(const Message& m) {
  Telemetry& t = telemetry_;
  const bool finite = finite3(m.f);
  switch (m.id) {
    case MessageId::FlyingStateChanged:
      t.has_flying_state = true;
      t.flying_state = m.flying_state;
      return;
    case MessageId::AttitudeChanged:
      if (!finite) break;
      t.has_attitude = true;
      t.roll_rad = m.f[0];
      t.pitch_rad = m.f[1];
      t.yaw_rad = m.f[2];
      return;
    case MessageId::SpeedChanged:
      if (!finite) break;
      t.has_speed = true;
      t.speed_north_mps = m.f[0];
      t.speed_east_mps = m.f[1];
      t.speed_down_mps = m.f[2];
      return;
    case MessageId::AltitudeChanged:
      if (!std::isfinite(m.altitude_m)) break;
      t.has_altitude = true;
      t.altitude_m = m.altitude_m;
      return;
    case MessageId::MaxTiltChanged:
      if (!finite) break;
      t.has_max_tilt = true;
      t.limits.max_tilt_deg = m.f[0];
      return;
    case MessageId::MaxVerticalSpeedChanged:
      if (!finite) break;
      t.has_max_vertical_speed = true;
      t.limits.max_vertical_speed_mps = m.f[0];
      return;
    case MessageId::MaxRotationSpeedChanged:
      if (!finite) break;
      t.has_max_rotation_speed = true;
      t.limits.max_rotation_speed_deg_s = m.f[0];
      return;
    case MessageId::BatteryStateChanged:
      if (m.battery_percent > 100) break;
      t.battery_percent = m.battery_percent;
      return;
    default:
      ++stats_.unknown_messages;  // a controller command coming from the drone
      return;
  }
  ++stats_.malformed_messages;  // non-finite or out-of-range values
}

void BebopLink::service_senders(std::int64_t now_ms) {
  std::lock_guard<std::mutex> lock(mutex_);
  ReliableSender::Outgoing out;
  // Emergency first: it must not wait behind a queue of settings.
  while (high_priority_sender_.poll(now_ms, seq_, out)) {
    send_frame_locked(FrameType::DataWithAck, buffer::kHighPriority, out.seq,
                      out.message->data.data(), out.message->size);
  }
  while (ack_sender_.poll(now_ms, seq_, out)) {
    send_frame_locked(FrameType::DataWithAck, buffer::kAck, out.seq, out.message->data.data(),
                      out.message->size);
  }
  if (now_ms >= next_ping_ms_) {
    std::uint8_t payload[8];
    const std::int64_t ns = net::monotonic_ns();
    put_u32(payload, static_cast<std::uint32_t>(ns / 1000000000LL));
    put_u32(payload + 4, static_cast<std::uint32_t>(ns % 1000000000LL));
    send_frame_locked(FrameType::Data, buffer::kPing, seq_.take(buffer::kPing), payload, 8);
    ++stats_.pings_sent;
    next_ping_ms_ = now_ms + config_.ping_period_ms;
  }
}

void BebopLink::pcmd_loop() {
  if (config_.pcmd_realtime_priority > 0) {
    // A steady 40 Hz matters more than anything else on the link; without the right this
    // fails and the thread runs at normal priority.
    sched_param sp{};
    sp.sched_priority = config_.pcmd_realtime_priority;
    pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  }
  const std::int64_t period_ns = static_cast<std::int64_t>(config_.pcmd_period_ms) * 1000000LL;
  std::int64_t slot_ns = net::monotonic_ns();
  while (running_.load()) {
    slot_ns += period_ns;
    timespec ts{static_cast<time_t>(slot_ns / 1000000000LL),
                static_cast<long>(slot_ns % 1000000000LL)};
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
    const std::int64_t now_ns = net::monotonic_ns();
    if (now_ns - slot_ns > period_ns) slot_ns = now_ns;  // fell behind (e.g. suspended): resync
    const MessageBytes m = encode(make_pcmd(unpack(piloting_.load())));
    std::lock_guard<std::mutex> lock(mutex_);
    send_frame_locked(FrameType::Data, buffer::kNonAck, seq_.take(buffer::kNonAck), m.data.data(),
                      m.size);
    ++stats_.pcmd_sent;
    if (now_ns - slot_ns > 5000000LL) ++stats_.pcmd_late;
  }
}

}  // namespace dodge::bebop
