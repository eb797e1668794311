#pragma once
// A recorded depth sequence (the replay layout of harness/README.md, read by
// dodge::port::DepthSequence) played in real time in place of the camera: each frame is
// re-stamped on CLOCK_MONOTONIC at its recorded spacing and carries the recorded camera pose,
// with the velocity from the neighbouring frames' poses.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "source/depth_source.hpp"

namespace dodge::port {
class DepthSequence;
}

namespace dodge::onboard {

class ReplaySource final : public DepthSource {
 public:
  ReplaySource();
  ~ReplaySource() override;
  // Opens and checks the sequence; false with error() ("dir/file: problem") on failure.
  bool open(const std::string& dir);
  SourceResult next(DepthFrame& frame, int timeout_ms) override;
  std::uint64_t dropped_frames() const override { return 0; }
  const std::string& error() const override { return error_; }
  std::size_t frame_count() const;
  double rate_hz() const;
  // The recorded camera (valid after open()).
  CameraIntrinsics intrinsics() const;
  int width() const;
  int height() const;

 private:
  std::unique_ptr<port::DepthSequence> sequence_;
  std::vector<std::uint16_t> mm_;  // decode buffer, sized once by the first frame
  std::size_t next_ = 0;
  bool started_ = false;
  double start_s_ = 0.0;  // monotonic time of frame 0
  std::string error_;
};

}  // namespace dodge::onboard
