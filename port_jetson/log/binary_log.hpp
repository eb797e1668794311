#pragma once
// The onboard binary log: what the executive saw and decided, written by its logging thread and
// read back by dodge-log-export (which turns it into the replay layout for dodge-replay).
//
// File: "DODGELOG" | u32 version = 1 | u32 0, then records, all little-endian:
//   u16 type | u16 0 | u32 payload bytes | payload
//   type 1 depth:   f64 t_s | u64 frame | u32 width | u32 height | f64 fx fy cx cy |
//                   u16 mm[width * height]
//   type 2 pose:    f64 t_s | f64 arrival_s | u64 frame (the depth frame it went with) | f64 p[3] | f64 q[4] (w x y z) | f64 v[3] |
//                   f64 sigma_p[9]
//   type 3 control: f64 t_s | f64 x[9] | f64 u[4] | u8 mode | u8 reason | u8 have_plan |
//                   u8 fallback | u8 pcmd_flag | i8 roll | i8 pitch | i8 yaw | i8 gaz |
//                   u8 flying_state | u8 link_lost | u8 dry_run | f64 depth_age_s |
//                   f64 pose_age_s | f64 solve_ms | i32 planner_status
//   type 4 event:   f64 t_s | text (no NUL)
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dodge/types.hpp"

namespace dodge::onboard {

enum class LogRecordType : std::uint16_t { Depth = 1, Pose = 2, Control = 3, Event = 4 };

struct PoseRecord {
  double t_s = 0, arrival_s = 0;
  std::uint64_t frame = 0;
  Vec3 p_w = Vec3::Zero();
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();
  Vec3 v_w = Vec3::Zero();
  Mat3 sigma_p_w = Mat3::Identity();
};

struct ControlRecord {
  double t_s = 0;
  StateVector x = StateVector::Zero();
  InputVector u = InputVector::Zero();
  std::uint8_t mode = 0, reason = 0, have_plan = 0, fallback = 0;
  std::uint8_t pcmd_flag = 0;
  std::int8_t roll = 0, pitch = 0, yaw = 0, gaz = 0;
  std::uint8_t flying_state = 0, link_lost = 0, dry_run = 0;
  double depth_age_s = 0, pose_age_s = 0, solve_ms = 0;
  std::int32_t planner_status = 0;
};

inline constexpr std::size_t kMaxEventText = 200;
struct EventRecord {
  double t_s = 0;
  char text[kMaxEventText + 1] = {0};
};

// Writes records through one FILE* with a large buffer. Not thread-safe: the logging thread owns it.
class BinaryLogWriter {
 public:
  BinaryLogWriter() = default;
  ~BinaryLogWriter() { close(); }
  BinaryLogWriter(const BinaryLogWriter&) = delete;
  BinaryLogWriter& operator=(const BinaryLogWriter&) = delete;

  bool open(const std::string& path, std::string& error);
  bool write_depth(double t_s, std::uint64_t frame, const DepthImageView& image,
                   const CameraIntrinsics& k);
  bool write_pose(const PoseRecord& r);
  bool write_control(const ControlRecord& r);
  bool write_event(const EventRecord& r);
  bool flush();
  void close();
  bool ok() const { return file_ != nullptr && !failed_; }

 private:
  bool write_record(LogRecordType type, const std::uint8_t* payload, std::size_t size);
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::vector<char> buffer_;
};

// One record read back; only the member of its type is filled.
struct LogRecord {
  LogRecordType type = LogRecordType::Event;
  double t_s = 0;
  std::uint64_t frame = 0;
  int width = 0, height = 0;
  CameraIntrinsics intrinsics;
  std::vector<std::uint16_t> depth_mm;
  PoseRecord pose;
  ControlRecord control;
  std::string text;
};

class BinaryLogReader {
 public:
  bool open(const std::string& path, std::string& error);
  // false at the end (error() empty) or on a malformed record (error() names file and offset).
  bool next(LogRecord& record);
  const std::string& error() const { return error_; }
  ~BinaryLogReader();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  long offset_ = 0;
  std::string error_;
  std::vector<std::uint8_t> payload_;
};

}  // namespace dodge::onboard
