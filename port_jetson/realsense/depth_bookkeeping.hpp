#pragma once
// The SDK-free half of the RealSense source: converting the camera's Z16 image (units of
// depth_scale metres) into the core's millimetre DepthImageView, the intrinsics, frame-counter
// gaps counted as drops, and mapping the camera's hardware timestamps onto CLOCK_MONOTONIC.
// realsense_source.cpp feeds these from librealsense2; the tests feed them directly.
#include <cstddef>
#include <cstdint>

#include "dodge/types.hpp"
#include "source/depth_source.hpp"

namespace dodge::onboard {

// One Z16 frame as the SDK hands it over.
struct RawDepthFrame {
  const std::uint16_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride_bytes = 0;
  double depth_scale_m = 0.001;    // metres per unit (D435: 0.001 by default)
  std::uint64_t frame_number = 0;  // the camera's counter
  double timestamp_ms = 0.0;       // the camera's hardware clock
  double arrival_s = 0.0;          // CLOCK_MONOTONIC when the frame reached us
};

enum class DepthConvertError : std::uint8_t {
  None = 0,
  NoData,
  BadSize,   // zero, or larger than the core's 848 x 480
  BadStride,
  BadScale,  // not finite or not positive
};
const char* to_string(DepthConvertError error);

// Copies raw into frame->pixels in millimetres (rounded, saturated at 65535; 0 stays 0).
// A scale of exactly 1 mm is a plain copy. frame is untouched on error.
DepthConvertError convert_depth(const RawDepthFrame& raw, DepthFrame& frame);

// From rs2_intrinsics' fx, fy, ppx, ppy. False (and out untouched) unless finite and positive
// focal lengths and a principal point inside the image.
bool make_intrinsics(double fx, double fy, double ppx, double ppy, int width, int height,
                     CameraIntrinsics& out);

// Frame-counter gaps: the D435 numbers frames consecutively, so a jump of k means k - 1 drops.
// A counter that goes backwards (a restarted stream) starts over without counting drops.
class FrameCounter {
 public:
  // Returns the frames dropped just before this one.
  std::uint64_t on_frame(std::uint64_t frame_number);
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t received() const { return received_; }
  std::uint64_t restarts() const { return restarts_; }

 private:
  bool have_last_ = false;
  std::uint64_t last_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t restarts_ = 0;
};

// Hardware timestamps onto CLOCK_MONOTONIC: offset = arrival - hardware, taking the smallest
// offset seen (the frame that waited least in USB and driver queues) over a sliding window, so
// that capture times keep the camera's precise spacing without its unknown epoch. A hardware
// clock that jumps (backwards, or away from the arrival clock by more than resync_s) resets it.
class TimestampMapper {
 public:
  explicit TimestampMapper(int window = 120, double resync_s = 0.5)
      : window_(window), resync_s_(resync_s) {}
  double to_monotonic(double hardware_ms, double arrival_s);
  std::uint64_t resyncs() const { return resyncs_; }

 private:
  int window_;
  double resync_s_;
  bool have_ = false;
  double last_hw_s_ = 0.0;
  double offset_s_ = 0.0;       // in use
  double window_min_s_ = 0.0;   // being gathered
  int in_window_ = 0;
  std::uint64_t resyncs_ = 0;
};

}  // namespace dodge::onboard
