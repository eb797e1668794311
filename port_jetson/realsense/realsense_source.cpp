// Written against librealsense2's C++ API (rs2::pipeline, rs2::config, rs2::frameset,
// rs2::depth_frame, rs2::depth_sensor, rs2::video_stream_profile). The SDK throws rs2::error;
// every call that can is inside a try block and turns into error().
#include "realsense_source.hpp"

#include <librealsense2/rs.hpp>

#include "net/socket.hpp"

namespace dodge::onboard {

struct RealSenseSource::Sdk {
  rs2::pipeline pipeline;
  rs2::config config;
  rs2::pipeline_profile profile;
};

RealSenseSource::RealSenseSource(RealSenseConfig config)
    : config_(std::move(config)), sdk_(new Sdk) {}

RealSenseSource::~RealSenseSource() {
  try {
    if (sdk_) sdk_->pipeline.stop();
  } catch (const rs2::error&) {
    // not started, or the device is gone: nothing to stop
  }
}

bool RealSenseSource::start() {
  try {
    if (!config_.serial.empty()) sdk_->config.enable_device(config_.serial);
    sdk_->config.enable_stream(RS2_STREAM_DEPTH, config_.width, config_.height, RS2_FORMAT_Z16,
                               config_.fps);
    sdk_->profile = sdk_->pipeline.start(sdk_->config);
    rs2::depth_sensor sensor = sdk_->profile.get_device().first<rs2::depth_sensor>();
    depth_scale_m_ = sensor.get_depth_scale();
    const rs2_intrinsics k = sdk_->profile.get_stream(RS2_STREAM_DEPTH)
                                 .as<rs2::video_stream_profile>()
                                 .get_intrinsics();
    if (!make_intrinsics(k.fx, k.fy, k.ppx, k.ppy, k.width, k.height, intrinsics_)) {
      error_ = "realsense: the device reports invalid depth intrinsics";
      return false;
    }
  } catch (const rs2::error& e) {
    error_ = std::string("realsense: ") + e.get_failed_function() + ": " + e.what();
    return false;
  }
  return true;
}

SourceResult RealSenseSource::next(DepthFrame& frame, int timeout_ms) {
  try {
    rs2::frameset frames;
    if (!sdk_->pipeline.try_wait_for_frames(&frames, static_cast<unsigned>(timeout_ms))) {
      return SourceResult::Timeout;
    }
    const double arrival_s = net::monotonic_s();
    rs2::depth_frame depth = frames.get_depth_frame();
    if (!depth) return SourceResult::Timeout;
    RawDepthFrame raw;
    raw.data = static_cast<const std::uint16_t*>(depth.get_data());
    raw.width = depth.get_width();
    raw.height = depth.get_height();
    raw.stride_bytes = depth.get_stride_in_bytes();
    raw.depth_scale_m = depth_scale_m_;
    raw.frame_number = depth.get_frame_number();
    // Hardware clock or the SDK's global time (both in ms); either is mapped onto ours.
    raw.timestamp_ms = depth.get_timestamp();
    raw.arrival_s = arrival_s;
    const DepthConvertError e = convert_depth(raw, frame);
    if (e != DepthConvertError::None) {
      error_ = std::string("realsense: frame ") + std::to_string(raw.frame_number) + ": " +
               to_string(e);
      return SourceResult::Error;
    }
    counter_.on_frame(raw.frame_number);
    frame.t_s = clock_.to_monotonic(raw.timestamp_ms, arrival_s);
    frame.intrinsics = intrinsics_;
    frame.has_pose = false;
    return SourceResult::Frame;
  } catch (const rs2::error& e) {
    error_ = std::string("realsense: ") + e.get_failed_function() + ": " + e.what();
    return SourceResult::Error;
  }
}

}  // namespace dodge::onboard
