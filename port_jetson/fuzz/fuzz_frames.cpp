// libFuzzer target: one UDP datagram from the network through the frame reader and, for every
// frame it accepts, the command decoder. Nothing may read outside the datagram or crash.
#include <cstddef>
#include <cstdint>

#include "bebop/commands.hpp"
#include "bebop/frame.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dodge::bebop::FrameReader reader(data, size);
  dodge::bebop::Frame frame;
  std::size_t consumed = 0;
  while (reader.next(frame)) {
    consumed += dodge::bebop::kFrameHeaderSize + frame.payload_size;
    if (consumed > size) __builtin_trap();  // a frame claimed bytes the datagram does not have
    dodge::bebop::Message m;
    if (dodge::bebop::decode(frame.payload, frame.payload_size, m) ==
        dodge::bebop::DecodeResult::Ok) {
      // What decodes must encode back to the same bytes.
      const dodge::bebop::MessageBytes again = dodge::bebop::encode(m);
      if (again.size != frame.payload_size) __builtin_trap();
      for (std::size_t i = 0; i < again.size; ++i) {
        if (again.data[i] != frame.payload[i]) __builtin_trap();
      }
    }
  }
  return 0;
}
