#pragma once
// Helpers for the tests that run the link against the fake drone on 127.0.0.1.
#include <chrono>
#include <cstdlib>
#include <functional>
#include <thread>

#include "bebop/link.hpp"
#include "fake_drone/fake_bebop.hpp"

namespace dodge::test {

// Polls cond every 5 ms until it holds or timeout_ms passes; returns whether it held.
inline bool wait_until(const std::function<bool()>& cond, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < deadline) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return cond();
}

// A link configured for the fake drone on loopback.
inline bebop::LinkConfig loopback_link(const bebop::FakeBebop& drone) {
  bebop::LinkConfig c;
  c.drone_address = "127.0.0.1";
  c.discovery_port = drone.discovery_port();
  c.bind_address = "127.0.0.1";
  c.d2c_port = 0;
  c.handshake_timeout_ms = 2000;
  return c;
}

// True under qemu (the jetson build sets DODGE_UNDER_EMULATOR for its tests).
inline bool under_emulator() { return std::getenv("DODGE_UNDER_EMULATOR") != nullptr; }

}  // namespace dodge::test
