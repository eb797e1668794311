// libFuzzer target: the drone's discovery reply (untrusted TCP bytes) through the JSON parser.
#include <cstddef>
#include <cstdint>

#include "bebop/discovery_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dodge::bebop::DiscoveryReply reply;
  const dodge::bebop::DiscoveryError e =
      dodge::bebop::parse_discovery_reply(reinterpret_cast<const char*>(data), size, reply);
  // An accepted reply always carries a usable port.
  if (e == dodge::bebop::DiscoveryError::None && reply.status == 0 &&
      (reply.c2d_port < 1 || reply.c2d_port > 65535)) {
    __builtin_trap();
  }
  return 0;
}
