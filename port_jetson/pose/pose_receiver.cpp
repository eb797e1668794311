#include "pose_receiver.hpp"

#include <sys/socket.h>

namespace dodge::onboard {

PoseReceiver::PoseReceiver(std::string bind_address, std::uint16_t port, PoseGateLimits limits)
    : bind_address_(std::move(bind_address)), port_(port), gate_(limits) {}

PoseReceiver::~PoseReceiver() { stop(); }

bool PoseReceiver::start(std::string& error) {
  std::string why;
  fd_ = net::open_udp(bind_address_, port_, why);
  if (!fd_.valid()) {
    error = "pose input: " + why;
    return false;
  }
  port_ = net::local_port(fd_.get());
  running_.store(true);
  thread_ = std::thread([this] { loop(); });
  return true;
}

void PoseReceiver::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  fd_.reset();
}

void PoseReceiver::loop() {
  // One byte more than the largest message, so an oversized datagram is seen as such.
  std::uint8_t buf[kMaxPoseMessageSize + 1];
  while (running_.load()) {
    if (!net::wait_readable(fd_.get(), 20)) continue;
    for (;;) {
      const ssize_t n = ::recv(fd_.get(), buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) break;
      const double now = net::monotonic_s();
      PoseMessage m;
      PoseError e = decode_pose_message(buf, static_cast<std::size_t>(n), m);
      if (e == PoseError::None) e = gate_.admit(m, now);
      std::lock_guard<std::mutex> lock(mutex_);
      if (e != PoseError::None) {
        ++rejected_[static_cast<int>(e)];
        continue;
      }
      latest_.message = m;
      latest_.arrival_s = now;
      ++latest_.count;
    }
  }
}

bool PoseReceiver::latest(PoseSample& out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (latest_.count == 0) return false;
  out = latest_;
  return true;
}

std::uint64_t PoseReceiver::rejected(PoseError reason) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rejected_[static_cast<int>(reason)];
}

std::uint64_t PoseReceiver::rejected_total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t total = 0;
  for (std::uint64_t r : rejected_) total += r;
  return total;
}

}  // namespace dodge::onboard
