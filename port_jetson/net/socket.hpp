#pragma once
// Thin POSIX socket helpers shared by the Bebop link, the pose receiver and the fake drone:
// an owning file descriptor, IPv4 address parsing, UDP/TCP set-up with time limits, and the
// monotonic clock every timer of the port reads.
#include <netinet/in.h>

#include <cstdint>
#include <string>

namespace dodge::net {

// Owns a file descriptor; closes it once.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& other) noexcept : fd_(other.release()) {}
  Fd& operator=(Fd&& other) noexcept {
    if (this != &other) {
      reset();
      fd_ = other.release();
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  int release() {
    const int fd = fd_;
    fd_ = -1;
    return fd;
  }
  void reset();

 private:
  int fd_ = -1;
};

// Dotted-quad IPv4 only (the drone's network has no DNS). False when text is not one.
bool parse_ipv4(const std::string& host, std::uint16_t port, sockaddr_in& out);

// A UDP socket bound to host:port (port 0: any free port). Empty Fd and error set on failure.
Fd open_udp(const std::string& bind_host, std::uint16_t port, std::string& error);
// A TCP listener on host:port (port 0: any free port).
Fd open_tcp_listener(const std::string& bind_host, std::uint16_t port, std::string& error);
// Connects TCP to addr within timeout_ms.
Fd tcp_connect(const sockaddr_in& addr, int timeout_ms, std::string& error);
// The port a bound socket got.
std::uint16_t local_port(int fd);
// True when fd is readable within timeout_ms (false on timeout or error).
bool wait_readable(int fd, int timeout_ms);

std::string to_string(const sockaddr_in& addr);

// CLOCK_MONOTONIC, the clock of every timer in port_jetson.
std::int64_t monotonic_ns();
inline std::int64_t monotonic_ms() { return monotonic_ns() / 1000000; }
inline double monotonic_s() { return static_cast<double>(monotonic_ns()) * 1e-9; }

}  // namespace dodge::net
