#include "socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dodge::net {

void Fd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool parse_ipv4(const std::string& host, std::uint16_t port, sockaddr_in& out) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) return false;
  out = a;
  return true;
}

namespace {

Fd open_bound(int type, const std::string& host, std::uint16_t port, std::string& error) {
  sockaddr_in addr{};
  if (!parse_ipv4(host, port, addr)) {
    error = "'" + host + "' is not an IPv4 address";
    return Fd();
  }
  Fd fd(::socket(AF_INET, type | SOCK_CLOEXEC, 0));
  if (!fd.valid()) {
    error = std::string("socket: ") + std::strerror(errno);
    return Fd();
  }
  const int one = 1;
  ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    error = "bind " + to_string(addr) + ": " + std::strerror(errno);
    return Fd();
  }
  return fd;
}

}  // namespace

Fd open_udp(const std::string& bind_host, std::uint16_t port, std::string& error) {
  return open_bound(SOCK_DGRAM, bind_host, port, error);
}

Fd open_tcp_listener(const std::string& bind_host, std::uint16_t port, std::string& error) {
  Fd fd = open_bound(SOCK_STREAM, bind_host, port, error);
  if (fd.valid() && ::listen(fd.get(), 4) != 0) {
    error = std::string("listen: ") + std::strerror(errno);
    return Fd();
  }
  return fd;
}

Fd tcp_connect(const sockaddr_in& addr, int timeout_ms, std::string& error) {
  Fd fd(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0));
  if (!fd.valid()) {
    error = std::string("socket: ") + std::strerror(errno);
    return Fd();
  }
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    if (errno != EINPROGRESS) {
      error = "connect " + to_string(addr) + ": " + std::strerror(errno);
      return Fd();
    }
    pollfd p{fd.get(), POLLOUT, 0};
    const int r = ::poll(&p, 1, timeout_ms);
    if (r == 0) {
      error = "connect " + to_string(addr) + ": no answer within " +
              std::to_string(timeout_ms) + " ms";
      return Fd();
    }
    int so_error = 0;
    socklen_t len = sizeof so_error;
    ::getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &so_error, &len);
    if (r < 0 || so_error != 0) {
      error = "connect " + to_string(addr) + ": " + std::strerror(r < 0 ? errno : so_error);
      return Fd();
    }
  }
  // Blocking again: reads below are bounded by wait_readable.
  const int flags = ::fcntl(fd.get(), F_GETFL, 0);
  ::fcntl(fd.get(), F_SETFL, flags & ~O_NONBLOCK);
  return fd;
}

std::uint16_t local_port(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)) != 0;
}

std::string to_string(const sockaddr_in& addr) {
  char buf[INET_ADDRSTRLEN] = {0};
  ::inet_ntop(AF_INET, &addr.sin_addr, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(ntohs(addr.sin_port));
}

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace dodge::net
