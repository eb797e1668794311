#pragma once
// A fake Bebop 2: the drone's side of BEBOP_PROTOCOL.md on a local address, for the tests and
// for dry runs of dodge-onboard on a bench. It answers the discovery handshake (or refuses it),
// acknowledges commands and drops retried copies, pings, sends navdata and events (retried until
// acknowledged), confirms settings within its own ranges, and walks the flying state through
// take-off and landing. It can drop a fraction of datagrams both ways, fall silent, or send
// raw bytes, and records what it received.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bebop/ack_buffers.hpp"
#include "bebop/commands.hpp"
#include "net/socket.hpp"

namespace dodge::bebop {

struct FakeBebopConfig {
  std::string address = "127.0.0.1";
  std::uint16_t discovery_port = 0;  // 0: any free port
  std::uint16_t c2d_port = 0;        // 0: any free port
  long refuse_status = 0;            // != 0: refuse every handshake with this status
  double drop_fraction = 0.0;        // of datagrams, each way
  std::uint32_t seed = 1;
  int ping_period_ms = 500;
  int navdata_period_ms = 100;
  int take_off_ms = 200;  // taking off -> hovering
  int landing_ms = 200;   // landing -> landed
  // The drone's accepted setting ranges (values outside are clipped, as the Bebop does).
  float max_tilt_min = 5, max_tilt_max = 30;
  float max_vz_min = 0.5f, max_vz_max = 2.5f;
  float max_rot_min = 10, max_rot_max = 200;
  int battery_percent = 87;
};

struct ReceivedCommand {
  Message message;
  std::uint8_t buffer_id = 0;
  std::uint8_t seq = 0;
  std::int64_t t_ns = 0;  // monotonic arrival time
};

class FakeBebop {
 public:
  explicit FakeBebop(FakeBebopConfig config);
  ~FakeBebop();
  FakeBebop(const FakeBebop&) = delete;
  FakeBebop& operator=(const FakeBebop&) = delete;

  bool start(std::string& error);
  void stop();

  std::uint16_t discovery_port() const { return discovery_port_; }
  std::uint16_t c2d_port() const { return c2d_port_; }
  // Silent: receives and sends nothing (the drone out of Wi-Fi range).
  void set_silent(bool silent) { silent_.store(silent); }
  // Sends raw bytes to the controller as one datagram (malformed-input tests).
  void send_raw(const std::uint8_t* data, std::size_t size);

  // Acknowledged commands, once each (retried copies dropped), in arrival order.
  std::vector<ReceivedCommand> commands() const;
  std::vector<std::int64_t> pcmd_arrivals_ns() const;
  PcmdArgs last_pcmd() const;
  std::uint64_t pcmd_count() const;
  FlyingState flying_state() const;
  int handshakes() const { return handshakes_.load(); }
  std::uint64_t duplicates_dropped() const;
  std::uint64_t pongs_received() const;
  std::uint64_t malformed_received() const;

 private:
  void discovery_loop();
  void udp_loop();
  void handle_datagram(const std::uint8_t* data, std::size_t size, std::int64_t now_ns);
  void handle_command(const Message& m, std::uint8_t buffer_id, std::uint8_t seq,
                      std::int64_t now_ns);
  void periodic(std::int64_t now_ns);
  void queue_event(const Message& m);
  void send_datagram(const std::uint8_t* data, std::size_t size);  // subject to drops
  void send_frame(std::uint8_t type, std::uint8_t buffer_id, std::uint8_t seq,
                  const std::uint8_t* payload, std::size_t size);
  void set_state(FlyingState s);
  void send_all_states();
  void send_all_settings();
  struct Setting {
    float current, min, max;
  };
  Setting& setting_for(MessageId id);  // MaxTilt, MaxVerticalSpeed or MaxRotationSpeed
  void queue_setting_changed(MessageId setting);
  float clip(float v, float lo, float hi) const { return v < lo ? lo : (v > hi ? hi : v); }

  FakeBebopConfig config_;
  net::Fd tcp_;
  net::Fd udp_;
  std::uint16_t discovery_port_ = 0;
  std::uint16_t c2d_port_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<bool> silent_{false};
  std::atomic<int> handshakes_{0};
  std::thread discovery_thread_;
  std::thread udp_thread_;

  mutable std::mutex mutex_;
  bool has_controller_ = false;
  sockaddr_in controller_{};
  std::mt19937 rng_;
  SequenceCounters seq_;
  ReliableSender events_;
  DuplicateFilter duplicates_;
  std::vector<ReceivedCommand> commands_;
  std::vector<std::int64_t> pcmd_arrivals_ns_;
  PcmdArgs last_pcmd_{};
  FlyingState state_ = FlyingState::Landed;
  std::int64_t state_deadline_ns_ = 0;
  Setting tilt_, vertical_speed_, rotation_speed_;  // the drone's current settings
  std::int64_t next_ping_ns_ = 0;
  std::int64_t next_navdata_ns_ = 0;
  std::uint64_t duplicates_dropped_ = 0;
  std::uint64_t pongs_received_ = 0;
  std::uint64_t malformed_received_ = 0;
  double altitude_m_ = 0;
};

}  // namespace dodge::bebop
