#include "depth_bookkeeping.hpp"

#include <cmath>
#include <cstring>

#include "dodge/capacity.hpp"
#include "dodge/validate.hpp"

namespace dodge::onboard {

const char* to_string(DepthConvertError error) {
  switch (error) {
    case DepthConvertError::None: return "none";
    case DepthConvertError::NoData: return "no pixel data";
    case DepthConvertError::BadSize: return "image size outside 1..848 x 1..480";
    case DepthConvertError::BadStride: return "row stride shorter than a row";
    case DepthConvertError::BadScale: return "depth scale not a positive number";
  }
  return "?";
}

DepthConvertError convert_depth(const RawDepthFrame& raw, DepthFrame& frame) {
  if (raw.data == nullptr) return DepthConvertError::NoData;
  if (raw.width < 1 || raw.height < 1 || raw.width > kMaxImageWidth ||
      raw.height > kMaxImageHeight) {
    return DepthConvertError::BadSize;
  }
  const std::size_t row_bytes = static_cast<std::size_t>(raw.width) * 2u;
  if (raw.stride_bytes < 0 || static_cast<std::size_t>(raw.stride_bytes) < row_bytes ||
      raw.stride_bytes % 2 != 0) {
    return DepthConvertError::BadStride;
  }
  if (!std::isfinite(raw.depth_scale_m) || raw.depth_scale_m <= 0.0) {
    return DepthConvertError::BadScale;
  }
  const double to_mm = raw.depth_scale_m * 1000.0;
  const bool plain_copy = std::fabs(to_mm - 1.0) < 1e-9;
  const int stride = raw.stride_bytes / 2;
  for (int v = 0; v < raw.height; ++v) {
    const std::uint16_t* src = raw.data + static_cast<std::ptrdiff_t>(v) * stride;
    std::uint16_t* dst = frame.pixels.get() + static_cast<std::ptrdiff_t>(v) * raw.width;
    if (plain_copy) {
      std::memcpy(dst, src, row_bytes);
      continue;
    }
    for (int u = 0; u < raw.width; ++u) {
      const double mm = std::round(src[u] * to_mm);
      dst[u] = mm >= 65535.0 ? 65535 : static_cast<std::uint16_t>(mm);
    }
  }
  frame.width = raw.width;
  frame.height = raw.height;
  frame.frame_number = raw.frame_number;
  return DepthConvertError::None;
}

bool make_intrinsics(double fx, double fy, double ppx, double ppy, int width, int height,
                     CameraIntrinsics& out) {
  CameraIntrinsics k{fx, fy, ppx, ppy};
  if (validate(k) != Status::Ok) return false;
  if (!(ppx >= 0.0 && ppx <= width && ppy >= 0.0 && ppy <= height)) return false;
  out = k;
  return true;
}

std::uint64_t FrameCounter::on_frame(std::uint64_t n) {
  ++received_;
  std::uint64_t dropped = 0;
  if (have_last_) {
    if (n > last_) {
      dropped = n - last_ - 1;
    } else {
      ++restarts_;  // repeated or backwards: a new stream, nothing to count
    }
  }
  have_last_ = true;
  last_ = n;
  dropped_ += dropped;
  return dropped;
}

double TimestampMapper::to_monotonic(double hardware_ms, double arrival_s) {
  const double hw_s = hardware_ms * 1e-3;
  const double offset = arrival_s - hw_s;
  const bool jumped = have_ && (hw_s <= last_hw_s_ || std::fabs(offset - offset_s_) > resync_s_);
  if (!have_ || jumped) {
    if (have_) ++resyncs_;
    have_ = true;
    offset_s_ = offset;
    window_min_s_ = offset;
    in_window_ = 1;
  } else {
    // The minimum offset so far in use at once; a full window replaces it, so a slow drift
    // between the two clocks is followed.
    if (offset < offset_s_) offset_s_ = offset;
    if (in_window_ == 0 || offset < window_min_s_) window_min_s_ = offset;
    if (++in_window_ >= window_) {
      offset_s_ = window_min_s_;
      in_window_ = 0;
    }
  }
  last_hw_s_ = hw_s;
  return hw_s + offset_s_;
}

}  // namespace dodge::onboard
