#pragma once
// The D435i depth stream through librealsense2: Z16 848 x 480 at 60 Hz, depth scale and
// intrinsics from the device, hardware timestamps mapped to CLOCK_MONOTONIC and frame-counter
// gaps counted as drops (depth_bookkeeping.hpp does the SDK-free part).
// Built only when CMake finds realsense2 (DODGE_HAVE_REALSENSE).
#include <memory>
#include <string>

#include "depth_bookkeeping.hpp"
#include "source/depth_source.hpp"

namespace dodge::onboard {

struct RealSenseConfig {
  int width = 848;
  int height = 480;
  int fps = 60;
  std::string serial;  // empty: the first device
};

class RealSenseSource final : public DepthSource {
 public:
  explicit RealSenseSource(RealSenseConfig config);
  ~RealSenseSource() override;
  // Opens the device and starts streaming; false with error() on failure.
  bool start();
  SourceResult next(DepthFrame& frame, int timeout_ms) override;
  std::uint64_t dropped_frames() const override { return counter_.dropped(); }
  const std::string& error() const override { return error_; }
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  double depth_scale_m() const { return depth_scale_m_; }

 private:
  struct Sdk;  // the rs2 objects, kept out of this header
  RealSenseConfig config_;
  std::unique_ptr<Sdk> sdk_;
  CameraIntrinsics intrinsics_;
  double depth_scale_m_ = 0.001;
  FrameCounter counter_;
  TimestampMapper clock_;
  std::string error_;
};

}  // namespace dodge::onboard
