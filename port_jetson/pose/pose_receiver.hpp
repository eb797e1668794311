#pragma once
// Receives pose messages (pose_message.hpp) on a UDP port in its own thread, keeps the newest
// admitted one and counts the rejected ones by reason. latest() is a bounded-lock copy.
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "net/socket.hpp"
#include "pose_message.hpp"

namespace dodge::onboard {

struct PoseSample {
  PoseMessage message;
  double arrival_s = 0.0;  // CLOCK_MONOTONIC
  std::uint64_t count = 0; // admitted so far; 0: none yet
};

class PoseReceiver {
 public:
  PoseReceiver(std::string bind_address, std::uint16_t port, PoseGateLimits limits = {});
  ~PoseReceiver();
  bool start(std::string& error);
  void stop();
  std::uint16_t port() const { return port_; }
  // The newest admitted message; false when none arrived yet.
  bool latest(PoseSample& out) const;
  std::uint64_t rejected(PoseError reason) const;
  std::uint64_t rejected_total() const;

 private:
  void loop();

  std::string bind_address_;
  std::uint16_t port_;
  PoseGate gate_;
  net::Fd fd_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  mutable std::mutex mutex_;
  PoseSample latest_;
  std::array<std::uint64_t, kPoseErrorCount> rejected_{};
};

}  // namespace dodge::onboard
