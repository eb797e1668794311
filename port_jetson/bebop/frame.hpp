#pragma once
// ARSDK3 network frames (BEBOP_PROTOCOL.md section 2): a 7-byte header
// `u8 type | u8 buffer_id | u8 seq | u32 size (LE, header included)` and a payload.
// One UDP datagram may carry several frames back to back; FrameReader walks them and stops
// at the first malformed one without reading past the datagram.
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace dodge::bebop {

inline constexpr std::size_t kFrameHeaderSize = 7;
// Largest datagram either side sends or accepts (the drone's navdata frames are far smaller).
inline constexpr std::size_t kMaxDatagramSize = 1500;

enum class FrameType : std::uint8_t {
  Ack = 1,
  Data = 2,
  DataLowLatency = 3,
  DataWithAck = 4,
};

// Buffer ids of section 2's table.
namespace buffer {
inline constexpr std::uint8_t kPing = 0;
inline constexpr std::uint8_t kPong = 1;
inline constexpr std::uint8_t kNonAck = 10;       // controller -> drone, PCMD
inline constexpr std::uint8_t kAck = 11;          // controller -> drone, acknowledged commands
inline constexpr std::uint8_t kHighPriority = 12; // controller -> drone, emergency
inline constexpr std::uint8_t kNavdata = 127;     // drone -> controller, not acknowledged
inline constexpr std::uint8_t kEvents = 126;      // drone -> controller, acknowledged
inline constexpr std::uint8_t kLowPriority = 125; // drone -> controller, video
// The buffer on which the frames of `id` are acknowledged.
constexpr std::uint8_t ack_of(std::uint8_t id) { return static_cast<std::uint8_t>(id + 128u); }
}  // namespace buffer

// A decoded frame; payload points into the datagram it was read from.
struct Frame {
  FrameType type = FrameType::Data;
  std::uint8_t buffer_id = 0;
  std::uint8_t seq = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
};

enum class FrameError : std::uint8_t {
  None = 0,
  TruncatedHeader,  // fewer than 7 bytes left
  SizeTooSmall,     // size field < 7
  SizeTooLarge,     // size field runs past the datagram
  UnknownType,      // type not in 1..4
};

const char* to_string(FrameError error);

// Writes one frame into out[0, capacity). Returns the bytes written, or 0 when it does not fit.
std::size_t encode_frame(FrameType type, std::uint8_t buffer_id, std::uint8_t seq,
                         const std::uint8_t* payload, std::size_t payload_size, std::uint8_t* out,
                         std::size_t capacity);

// Iterates the frames of one datagram. next() returns false at the end or on the first
// malformed frame (error() then says which); frames before it stay valid.
class FrameReader {
 public:
  FrameReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool next(Frame& frame);
  FrameError error() const { return error_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
  FrameError error_ = FrameError::None;
};

// Little-endian helpers shared by the codecs.
inline void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline void put_u64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
inline std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

inline void put_f32(std::uint8_t* p, float v) {
  std::uint32_t u;
  std::memcpy(&u, &v, 4);
  put_u32(p, u);
}
inline float get_f32(const std::uint8_t* p) {
  const std::uint32_t u = get_u32(p);
  float v;
  std::memcpy(&v, &u, 4);
  return v;
}
inline void put_f64(std::uint8_t* p, double v) {
  std::uint64_t u;
  std::memcpy(&u, &v, 8);
  put_u64(p, u);
}
inline double get_f64(const std::uint8_t* p) {
  const std::uint64_t u = get_u64(p);
  double v;
  std::memcpy(&v, &u, 8);
  return v;
}

}  // namespace dodge::bebop
