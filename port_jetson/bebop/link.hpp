#pragma once
// The Wi-Fi link to a Parrot Bebop 2 over its own protocol (BEBOP_PROTOCOL.md): discovery over
// TCP, then UDP frames. Two threads: the receiver (acks, pongs, events, navdata, retries, pings,
// link-loss watch) and the PCMD thread, which sends the latest PilotingCommand every 25 ms on an
// absolute-time grid. The link reports; the executive decides what to do about it.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "ack_buffers.hpp"
#include "commands.hpp"
#include "frame.hpp"
#include "net/socket.hpp"
#include "piloting_command.hpp"

namespace dodge::bebop {

struct LinkConfig {
  std::string drone_address = "192.168.42.1";
  std::uint16_t discovery_port = 44444;
  std::string bind_address = "0.0.0.0";
  std::uint16_t d2c_port = 43210;  // 0: any free port (tests)
  std::string controller_name = "dodge";
  int handshake_timeout_ms = 5000;
  int link_loss_timeout_ms = 5000;
  int pcmd_period_ms = 25;  // 40 Hz
  // SCHED_FIFO priority of the PCMD thread where permitted (root or CAP_SYS_NICE); 0: normal.
  int pcmd_realtime_priority = 50;
  int ping_period_ms = 500;
  RetryPolicy ack_policy{150, 5};
  RetryPolicy high_priority_policy{150, -1};  // emergency: until acknowledged
  // false (dry run): discovery, pings, acks and state queries only; no settings, no piloting.
  bool send_commands = true;
};

// What the drone last told us. Fields are valid once their has_ flag is set.
struct Telemetry {
  bool has_flying_state = false;
  FlyingState flying_state = FlyingState::Landed;
  bool has_attitude = false;
  float roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  bool has_speed = false;
  float speed_north_mps = 0, speed_east_mps = 0, speed_down_mps = 0;
  bool has_altitude = false;
  double altitude_m = 0;
  int battery_percent = -1;
  // Settings as confirmed by the *Changed events (current values).
  bool has_max_tilt = false, has_max_vertical_speed = false, has_max_rotation_speed = false;
  DroneLimits limits{};
  std::int64_t last_rx_ms = 0;  // monotonic time of the last datagram from the drone
};

struct LinkStats {
  std::uint64_t datagrams_received = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t malformed_datagrams = 0;  // a frame header that lied; rest of the datagram dropped
  std::uint64_t malformed_messages = 0;   // a known command with wrong size or values
  std::uint64_t unknown_messages = 0;     // well-formed commands dodge does not use
  std::uint64_t unknown_buffers = 0;
  std::uint64_t duplicates_dropped = 0;
  std::uint64_t acks_sent = 0;
  std::uint64_t pongs_sent = 0;
  std::uint64_t pings_sent = 0;
  std::uint64_t pcmd_sent = 0;
  std::uint64_t pcmd_late = 0;  // sent more than 5 ms after its slot
  std::uint64_t retries = 0;
  std::uint64_t gave_up = 0;
  std::uint64_t send_errors = 0;
  double last_ping_rtt_ms = -1;
};

class BebopLink {
 public:
  explicit BebopLink(LinkConfig config);
  ~BebopLink();
  BebopLink(const BebopLink&) = delete;
  BebopLink& operator=(const BebopLink&) = delete;

  // Discovery handshake, UDP set-up, threads; asks the drone for all its states and settings.
  // On failure returns false with a one-line reason in error.
  bool connect(std::string& error);
  // Sends a zero PCMD (the drone keeps the last one), then stops the threads.
  void disconnect();
  bool connected() const { return running_.load(); }

  // Acknowledged commands. Each returns a ticket for command_outcome(), 0 when not sent
  // (dry run, not connected, queue full).
  std::uint32_t send_settings(const DroneLimits& limits);  // ticket of the last of the three
  std::uint32_t take_off();
  std::uint32_t land();
  std::uint32_t emergency();
  std::uint32_t send(const Message& message);  // any acknowledged command (buffer 11 or 12)
  CommandOutcome command_outcome(std::uint32_t ticket) const;

  // True once the drone's *Changed events report these limits (to 0.5 %).
  bool settings_confirmed(const DroneLimits& wanted) const;

  // The command the PCMD thread sends from its next slot on.
  void set_piloting(const PilotingCommand& command);

  Telemetry telemetry() const;
  LinkStats stats() const;
  // No datagram from the drone for link_loss_timeout_ms.
  bool link_lost() const;
  // Monotonic ms when the receiver first saw the current loss (0 when not lost).
  std::int64_t link_lost_since_ms() const { return lost_since_ms_.load(); }
  std::uint16_t d2c_port() const { return d2c_port_; }
  std::uint16_t c2d_port() const { return c2d_port_; }

 private:
  bool handshake(std::string& error);
  void receive_loop();
  void pcmd_loop();
  void handle_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now_ms);
  void handle_frame(const Frame& frame);
  void handle_message(const Message& m);
  void service_senders(std::int64_t now_ms);
  std::uint32_t enqueue(const Message& message);
  // Encodes one frame and sends it in its own datagram. Callers hold mutex_.
  void send_frame_locked(FrameType type, std::uint8_t buffer_id, std::uint8_t seq,
                         const std::uint8_t* payload, std::size_t size);

  LinkConfig config_;
  net::Fd udp_;
  sockaddr_in drone_addr_{};
  std::uint16_t d2c_port_ = 0;
  std::uint16_t c2d_port_ = 0;

  mutable std::mutex mutex_;  // guards everything below up to the atomics
  SequenceCounters seq_;
  ReliableSender ack_sender_;
  ReliableSender high_priority_sender_;
  DuplicateFilter duplicates_;
  Telemetry telemetry_;
  LinkStats stats_;
  std::int64_t next_ping_ms_ = 0;
  std::uint8_t tx_[kMaxDatagramSize];

  std::atomic<std::uint64_t> piloting_{0};  // packed PcmdArgs (flag, roll, pitch, yaw, gaz)
  std::atomic<bool> running_{false};
  std::atomic<std::int64_t> lost_since_ms_{0};
  std::thread receiver_;
  std::thread pcmd_;
};

}  // namespace dodge::bebop
