// dodge-fake-bebop: the fake drone of the tests as a program, for dry runs of dodge-onboard on a
// bench without a Bebop.
//   dodge-fake-bebop [--address 127.0.0.1] [--discovery-port 44444] [--drop FRACTION]
//                    [--refuse STATUS] [--duration S]
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "fake_drone/fake_bebop.hpp"
#include "net/socket.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "dodge-fake-bebop: %s\n", message.c_str());
  std::fprintf(stderr,
               "usage: dodge-fake-bebop [--address IP] [--discovery-port N] [--drop FRACTION]\n"
               "                        [--refuse STATUS] [--duration S]\n");
  std::exit(2);
}

double number(const char* text, const std::string& name) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0') usage_error(name + " '" + text + "' is not a number");
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  dodge::bebop::FakeBebopConfig c;
  c.discovery_port = 44444;
  double duration_s = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) usage_error(k == "--help" ? "" : k + " needs a value");
    const char* v = argv[++i];
    if (k == "--address") c.address = v;
    else if (k == "--discovery-port") {
      const double p = number(v, k);
      if (p < 0 || p > 65535) usage_error("--discovery-port out of range");
      c.discovery_port = static_cast<std::uint16_t>(p);
    } else if (k == "--drop") {
      c.drop_fraction = number(v, k);
      if (c.drop_fraction < 0 || c.drop_fraction >= 1) usage_error("--drop must be in [0, 1)");
    } else if (k == "--refuse") c.refuse_status = static_cast<long>(number(v, k));
    else if (k == "--duration") duration_s = number(v, k);
    else usage_error("unknown argument '" + k + "'");
  }
  dodge::bebop::FakeBebop drone(c);
  std::string error;
  if (!drone.start(error)) {
    std::fprintf(stderr, "dodge-fake-bebop: %s\n", error.c_str());
    return 1;
  }
  std::printf("dodge-fake-bebop: discovery on %s:%u, c2d port %u\n", c.address.c_str(),
              drone.discovery_port(), drone.c2d_port());
  std::fflush(stdout);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const double start = dodge::net::monotonic_s();
  while (!g_stop.load() && (duration_s <= 0 || dodge::net::monotonic_s() - start < duration_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  drone.stop();
  std::printf("dodge-fake-bebop: %d handshakes, %llu PCMD, %zu acknowledged commands, "
              "final state %s\n",
              drone.handshakes(), static_cast<unsigned long long>(drone.pcmd_count()),
              drone.commands().size(), dodge::bebop::to_string(drone.flying_state()));
  return 0;
}
