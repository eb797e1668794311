#include "replay_source.hpp"

#include <time.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "dodge/port/depth_sequence.hpp"
#include "net/socket.hpp"

namespace dodge::onboard {

ReplaySource::ReplaySource() = default;
ReplaySource::~ReplaySource() = default;

bool ReplaySource::open(const std::string& dir) {
  try {
    sequence_ = std::make_unique<port::DepthSequence>(port::DepthSequence::open(dir));
  } catch (const std::exception& e) {
    error_ = e.what();
    return false;
  }
  const port::CameraConfig& c = sequence_->camera();
  if (c.width > kMaxImageWidth || c.height > kMaxImageHeight) {
    error_ = dir + "/camera.yaml: image " + std::to_string(c.width) + "x" +
             std::to_string(c.height) + " is larger than the core's 848x480";
    return false;
  }
  if (sequence_->frames().empty()) {
    error_ = dir + ": no depth frames";
    return false;
  }
  return true;
}

std::size_t ReplaySource::frame_count() const { return sequence_ ? sequence_->frames().size() : 0; }

CameraIntrinsics ReplaySource::intrinsics() const {
  return sequence_ ? sequence_->camera().intrinsics : CameraIntrinsics{};
}
int ReplaySource::width() const { return sequence_ ? sequence_->camera().width : 0; }
int ReplaySource::height() const { return sequence_ ? sequence_->camera().height : 0; }

double ReplaySource::rate_hz() const {
  if (!sequence_ || sequence_->frames().size() < 2) return 0.0;
  const auto& f = sequence_->frames();
  return static_cast<double>(f.size() - 1) / (f.back().t_s - f.front().t_s);
}

SourceResult ReplaySource::next(DepthFrame& frame, int timeout_ms) {
  if (!sequence_) {
    error_ = "replay: no sequence open";
    return SourceResult::Error;
  }
  const auto& frames = sequence_->frames();
  if (next_ >= frames.size()) return SourceResult::End;
  const double now = net::monotonic_s();
  if (!started_) {
    started_ = true;
    start_s_ = now;
  }
  const double due_s = start_s_ + (frames[next_].t_s - frames.front().t_s);
  if (due_s - now > timeout_ms * 1e-3) {
    const double until = now + timeout_ms * 1e-3;
    timespec ts{static_cast<time_t>(until), static_cast<long>((until - static_cast<time_t>(until)) * 1e9)};
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    return SourceResult::Timeout;
  }
  if (due_s > now) {
    timespec ts{static_cast<time_t>(due_s), static_cast<long>((due_s - static_cast<time_t>(due_s)) * 1e9)};
    ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
  const std::size_t i = next_++;
  try {
    sequence_->read_frame(i, mm_);
    const port::CameraConfig& c = sequence_->camera();
    std::copy(mm_.begin(), mm_.end(), frame.pixels.get());
    frame.width = c.width;
    frame.height = c.height;
    frame.intrinsics = c.intrinsics;
    frame.frame_number = static_cast<std::uint64_t>(frames[i].index);
    const double shift = start_s_ - frames.front().t_s;  // recorded time -> monotonic
    frame.t_s = frames[i].t_s + shift;
    frame.pose = sequence_->camera_pose_of(i);
    frame.pose.t_s += shift;
    // Velocity: central difference of the recorded poses (one-sided at the ends).
    const std::size_t a = i > 0 ? i - 1 : i;
    const std::size_t b = i + 1 < frames.size() ? i + 1 : i;
    frame.v_w.setZero();
    if (b > a) {
      const double dt = frames[b].t_s - frames[a].t_s;
      if (dt > 0.0) {
        frame.v_w = (sequence_->camera_pose_of(b).p_w - sequence_->camera_pose_of(a).p_w) / dt;
      }
    }
    frame.has_pose = true;
  } catch (const std::exception& e) {
    error_ = e.what();
    return SourceResult::Error;
  }
  return SourceResult::Frame;
}

}  // namespace dodge::onboard
