#pragma once
// A depth source and a planner the executive tests drive by hand: the source makes 16 x 12
// frames at 60 Hz with a pose (as a replay does) and can pause or end; the planner returns a
// set command, in fallback or not, and counts its calls.
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>

#include "executive/planner.hpp"
#include "net/socket.hpp"
#include "source/depth_source.hpp"

namespace dodge::test {

class ScriptedSource final : public onboard::DepthSource {
 public:
  std::atomic<bool> paused{false};
  std::atomic<bool> ended{false};

  onboard::SourceResult next(onboard::DepthFrame& frame, int timeout_ms) override {
    if (ended.load()) return onboard::SourceResult::End;
    const std::int64_t period_ns = 16666667;
    if (next_ns_ == 0) next_ns_ = net::monotonic_ns();
    const std::int64_t wait_ns = next_ns_ - net::monotonic_ns();
    if (wait_ns > static_cast<std::int64_t>(timeout_ms) * 1000000) {
      std::this_thread::sleep_for(std::chrono::milliseconds(timeout_ms));
      return onboard::SourceResult::Timeout;
    }
    if (wait_ns > 0) std::this_thread::sleep_for(std::chrono::nanoseconds(wait_ns));
    next_ns_ += period_ns;
    if (paused.load()) return onboard::SourceResult::Timeout;
    frame.width = 16;
    frame.height = 12;
    for (int i = 0; i < 16 * 12; ++i) frame.pixels[i] = static_cast<std::uint16_t>(2000 + i);
    frame.t_s = net::monotonic_s();
    frame.frame_number = count_++;
    frame.intrinsics = CameraIntrinsics{10, 10, 8, 6};
    frame.has_pose = true;
    frame.pose = PoseEstimate{};
    frame.pose.t_s = frame.t_s;
    frame.pose.p_w = Vec3(0.01 * static_cast<double>(count_), 0, 1);
    frame.v_w = Vec3(0.6, 0, 0);
    return onboard::SourceResult::Frame;
  }
  std::uint64_t dropped_frames() const override { return 0; }
  const std::string& error() const override { return error_; }

 private:
  std::int64_t next_ns_ = 0;
  std::uint64_t count_ = 0;
  std::string error_;
};

class ScriptedPlanner final : public onboard::Planner {
 public:
  std::atomic<int> depth_calls{0};
  std::atomic<int> control_calls{0};
  std::atomic<bool> fallback{false};

  void set_command(const InputVector& u, const InputVector& fallback_u) {
    std::lock_guard<std::mutex> lock(mutex_);
    u_ = u;
    fallback_u_ = fallback_u;
  }
  void on_depth(const DepthImageView& image, const CameraIntrinsics&, const PoseEstimate&) override {
    if (image.width == 16) depth_calls.fetch_add(1);
  }
  onboard::PlannerOutput on_control(double, const MavState&, const Goal&) override {
    control_calls.fetch_add(1);
    std::lock_guard<std::mutex> lock(mutex_);
    onboard::PlannerOutput out;
    out.valid = true;
    out.fallback = fallback.load();
    out.u = out.fallback ? fallback_u_ : u_;
    return out;
  }

 private:
  std::mutex mutex_;
  InputVector u_ = InputVector::Zero();
  InputVector fallback_u_ = InputVector::Zero();
};

}  // namespace dodge::test
