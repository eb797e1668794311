#include "frame.hpp"

#include <cstring>

namespace dodge::bebop {

const char* to_string(FrameError error) {
  switch (error) {
    case FrameError::None: return "none";
    case FrameError::TruncatedHeader: return "truncated header";
    case FrameError::SizeTooSmall: return "size field smaller than the header";
    case FrameError::SizeTooLarge: return "size field runs past the datagram";
    case FrameError::UnknownType: return "unknown frame type";
  }
  return "?";
}

std::size_t encode_frame(FrameType type, std::uint8_t buffer_id, std::uint8_t seq,
                         const std::uint8_t* payload, std::size_t payload_size, std::uint8_t* out,
                         std::size_t capacity) {
  const std::size_t total = kFrameHeaderSize + payload_size;
  if (total > capacity || total > 0xFFFFFFFFu || (payload_size > 0 && payload == nullptr)) return 0;
  out[0] = static_cast<std::uint8_t>(type);
  out[1] = buffer_id;
  out[2] = seq;
  put_u32(out + 3, static_cast<std::uint32_t>(total));
  if (payload_size > 0) std::memcpy(out + kFrameHeaderSize, payload, payload_size);
  return total;
}

bool FrameReader::next(Frame& frame) {
  if (error_ != FrameError::None || offset_ >= size_) return false;
  const std::size_t left = size_ - offset_;
  const std::uint8_t* p = data_ + offset_;
  if (left < kFrameHeaderSize) {
    error_ = FrameError::TruncatedHeader;
    return false;
  }
  const std::uint8_t type = p[0];
  if (type < 1 || type > 4) {
    error_ = FrameError::UnknownType;
    return false;
  }
  const std::uint32_t size = get_u32(p + 3);
  if (size < kFrameHeaderSize) {
    error_ = FrameError::SizeTooSmall;
    return false;
  }
  if (size > left) {
    error_ = FrameError::SizeTooLarge;
    return false;
  }
  frame.type = static_cast<FrameType>(type);
  frame.buffer_id = p[1];
  frame.seq = p[2];
  frame.payload = p + kFrameHeaderSize;
  frame.payload_size = size - kFrameHeaderSize;
  offset_ += size;
  return true;
}

}  // namespace dodge::bebop
