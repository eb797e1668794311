#pragma once
// What the executive's camera thread reads: an owning depth frame with its buffer allocated once,
// and the interface both the RealSense camera and the recorded-sequence replay implement.
#include <cstdint>
#include <memory>
#include <string>

#include "dodge/capacity.hpp"
#include "dodge/types.hpp"

namespace dodge::onboard {

struct DepthFrame {
  DepthFrame() : pixels(new std::uint16_t[kMaxImagePixels]()) {}
  std::unique_ptr<std::uint16_t[]> pixels;  // millimetres, 0 = no data, stride = width
  int width = 0;
  int height = 0;
  double t_s = 0.0;            // capture time on CLOCK_MONOTONIC
  std::uint64_t frame_number = 0;
  CameraIntrinsics intrinsics;
  // Pose at capture time, when the source knows it (a replay); live sources leave it unset.
  bool has_pose = false;
  PoseEstimate pose;
  Vec3 v_w = Vec3::Zero();

  DepthImageView view() const {
    DepthImageView v;
    v.data = pixels.get();
    v.width = width;
    v.height = height;
    v.stride = width;
    v.t_s = t_s;
    return v;
  }
};

enum class SourceResult : std::uint8_t { Frame, Timeout, End, Error };

class DepthSource {
 public:
  virtual ~DepthSource() = default;
  // Fills frame with the next image, waiting at most timeout_ms. End: a finite source is done.
  virtual SourceResult next(DepthFrame& frame, int timeout_ms) = 0;
  virtual std::uint64_t dropped_frames() const = 0;
  // The last error in one line (file or device and the problem), for SourceResult::Error.
  virtual const std::string& error() const = 0;
};

}  // namespace dodge::onboard
