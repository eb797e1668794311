#include "binary_log.hpp"

#include <cerrno>
#include <cstring>

#include "bebop/frame.hpp"
#include "dodge/capacity.hpp"

namespace dodge::onboard {
namespace {

constexpr char kMagic[8] = {'D', 'O', 'D', 'G', 'E', 'L', 'O', 'G'};
constexpr std::uint32_t kVersion = 1;
constexpr std::size_t kControlSize = 8 + 72 + 32 + 12 + 24 + 4;
constexpr std::size_t kPoseSize = 8 * (3 + 3 + 4 + 3 + 9);
constexpr std::size_t kDepthHeader = 8 + 8 + 4 + 4 + 32;

// Serialises little-endian into a fixed buffer.
class Out {
 public:
  explicit Out(std::uint8_t* p) : p_(p) {}
  void f64(double v) {
    bebop::put_f64(p_ + n_, v);
    n_ += 8;
  }
  void u64(std::uint64_t v) {
    bebop::put_u64(p_ + n_, v);
    n_ += 8;
  }
  void u32(std::uint32_t v) {
    bebop::put_u32(p_ + n_, v);
    n_ += 4;
  }
  void u8(std::uint8_t v) { p_[n_++] = v; }
  std::size_t size() const { return n_; }

 private:
  std::uint8_t* p_;
  std::size_t n_ = 0;
};

class In {
 public:
  In(const std::uint8_t* p, std::size_t size) : p_(p), size_(size) {}
  double f64() { return take(8) ? bebop::get_f64(p_ + n_ - 8) : 0.0; }
  std::uint64_t u64() { return take(8) ? bebop::get_u64(p_ + n_ - 8) : 0; }
  std::uint32_t u32() { return take(4) ? bebop::get_u32(p_ + n_ - 4) : 0; }
  std::uint8_t u8() { return take(1) ? p_[n_ - 1] : 0; }
  bool ok() const { return ok_; }

 private:
  bool take(std::size_t k) {
    if (!ok_ || size_ - n_ < k) {
      ok_ = false;
      return false;
    }
    n_ += k;
    return true;
  }
  const std::uint8_t* p_;
  std::size_t size_;
  std::size_t n_ = 0;
  bool ok_ = true;
};

}  // namespace

bool BinaryLogWriter::open(const std::string& path, std::string& error) {
  close();
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  buffer_.resize(1 << 22);  // 4 MiB: a few depth frames between flushes
  std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
  std::uint8_t header[16];
  std::memcpy(header, kMagic, 8);
  bebop::put_u32(header + 8, kVersion);
  bebop::put_u32(header + 12, 0);
  failed_ = std::fwrite(header, 1, sizeof header, file_) != sizeof header;
  if (failed_) error = path + ": write failed";
  return !failed_;
}

bool BinaryLogWriter::write_record(LogRecordType type, const std::uint8_t* payload,
                                   std::size_t size) {
  if (file_ == nullptr || failed_) return false;
  std::uint8_t header[8];
  bebop::put_u16(header, static_cast<std::uint16_t>(type));
  bebop::put_u16(header + 2, 0);
  bebop::put_u32(header + 4, static_cast<std::uint32_t>(size));
  if (std::fwrite(header, 1, 8, file_) != 8 || std::fwrite(payload, 1, size, file_) != size) {
    failed_ = true;
  }
  return !failed_;
}

bool BinaryLogWriter::write_depth(double t_s, std::uint64_t frame, const DepthImageView& image,
                                  const CameraIntrinsics& k) {
  if (file_ == nullptr || failed_ || image.data == nullptr || image.width <= 0 || image.height <= 0) {
    return false;
  }
  std::uint8_t head[kDepthHeader];
  Out o(head);
  o.f64(t_s);
  o.u64(frame);
  o.u32(static_cast<std::uint32_t>(image.width));
  o.u32(static_cast<std::uint32_t>(image.height));
  o.f64(k.fx);
  o.f64(k.fy);
  o.f64(k.cx);
  o.f64(k.cy);
  const std::size_t pixels = static_cast<std::size_t>(image.width) * image.height;
  std::uint8_t header[8];
  bebop::put_u16(header, static_cast<std::uint16_t>(LogRecordType::Depth));
  bebop::put_u16(header + 2, 0);
  bebop::put_u32(header + 4, static_cast<std::uint32_t>(kDepthHeader + 2 * pixels));
  if (std::fwrite(header, 1, 8, file_) != 8 || std::fwrite(head, 1, kDepthHeader, file_) != kDepthHeader) {
    failed_ = true;
    return false;
  }
  // Rows as they are (the hosts and the Jetson are little-endian, like the format).
  static_assert(sizeof(std::uint16_t) == 2, "16-bit pixels");
  for (int v = 0; v < image.height && !failed_; ++v) {
    const std::uint16_t* row = image.data + static_cast<std::ptrdiff_t>(v) * image.stride;
    if (std::fwrite(row, 2, static_cast<std::size_t>(image.width), file_) !=
        static_cast<std::size_t>(image.width)) {
      failed_ = true;
    }
  }
  return !failed_;
}

bool BinaryLogWriter::write_pose(const PoseRecord& r) {
  std::uint8_t b[kPoseSize];
  Out o(b);
  o.f64(r.t_s);
  o.f64(r.arrival_s);
  o.u64(r.frame);
  for (int i = 0; i < 3; ++i) o.f64(r.p_w[i]);
  o.f64(r.q_wb.w());
  o.f64(r.q_wb.x());
  o.f64(r.q_wb.y());
  o.f64(r.q_wb.z());
  for (int i = 0; i < 3; ++i) o.f64(r.v_w[i]);
  for (int i = 0; i < 9; ++i) o.f64(r.sigma_p_w(i / 3, i % 3));
  return write_record(LogRecordType::Pose, b, o.size());
}

bool BinaryLogWriter::write_control(const ControlRecord& r) {
  std::uint8_t b[kControlSize];
  Out o(b);
  o.f64(r.t_s);
  for (int i = 0; i < kStateDim; ++i) o.f64(r.x[i]);
  for (int i = 0; i < kInputDim; ++i) o.f64(r.u[i]);
  for (std::uint8_t v : {r.mode, r.reason, r.have_plan, r.fallback, r.pcmd_flag,
                         static_cast<std::uint8_t>(r.roll), static_cast<std::uint8_t>(r.pitch),
                         static_cast<std::uint8_t>(r.yaw), static_cast<std::uint8_t>(r.gaz),
                         r.flying_state, r.link_lost, r.dry_run}) {
    o.u8(v);
  }
  o.f64(r.depth_age_s);
  o.f64(r.pose_age_s);
  o.f64(r.solve_ms);
  o.u32(static_cast<std::uint32_t>(r.planner_status));
  return write_record(LogRecordType::Control, b, o.size());
}

bool BinaryLogWriter::write_event(const EventRecord& r) {
  std::uint8_t b[8 + kMaxEventText];
  Out o(b);
  o.f64(r.t_s);
  const std::size_t n = strnlen(r.text, kMaxEventText);
  std::memcpy(b + 8, r.text, n);
  return write_record(LogRecordType::Event, b, 8 + n);
}

bool BinaryLogWriter::flush() {
  if (file_ == nullptr) return false;
  if (std::fflush(file_) != 0) failed_ = true;
  return !failed_;
}

void BinaryLogWriter::close() {
  if (file_ != nullptr) {
    if (std::fclose(file_) != 0) failed_ = true;
    file_ = nullptr;
  }
}

BinaryLogReader::~BinaryLogReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool BinaryLogReader::open(const std::string& path, std::string& error) {
  path_ = path;
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::uint8_t header[16];
  if (std::fread(header, 1, 16, file_) != 16 || std::memcmp(header, kMagic, 8) != 0) {
    error = path + ": not a dodge binary log (no DODGELOG header)";
    return false;
  }
  if (bebop::get_u32(header + 8) != kVersion) {
    error = path + ": unsupported log version " + std::to_string(bebop::get_u32(header + 8));
    return false;
  }
  offset_ = 16;
  return true;
}

bool BinaryLogReader::next(LogRecord& r) {
  if (file_ == nullptr || !error_.empty()) return false;
  std::uint8_t header[8];
  const std::size_t got = std::fread(header, 1, 8, file_);
  if (got == 0 && std::feof(file_)) return false;
  const auto fail = [&](const std::string& why) {
    error_ = path_ + ": record at byte " + std::to_string(offset_) + ": " + why;
    return false;
  };
  if (got != 8) return fail("truncated header");
  const std::uint16_t type = bebop::get_u16(header);
  const std::uint32_t size = bebop::get_u32(header + 4);
  const std::size_t max_size = kDepthHeader + 2u * kMaxImagePixels;
  if (size > max_size) return fail("payload size " + std::to_string(size) + " too large");
  payload_.resize(size);
  if (std::fread(payload_.data(), 1, size, file_) != size) return fail("truncated payload");
  In in(payload_.data(), size);
  r.t_s = in.f64();
  switch (type) {
    case static_cast<std::uint16_t>(LogRecordType::Depth): {
      r.type = LogRecordType::Depth;
      r.frame = in.u64();
      r.width = static_cast<int>(in.u32());
      r.height = static_cast<int>(in.u32());
      r.intrinsics.fx = in.f64();
      r.intrinsics.fy = in.f64();
      r.intrinsics.cx = in.f64();
      r.intrinsics.cy = in.f64();
      if (!in.ok() || r.width < 1 || r.height < 1 || r.width > kMaxImageWidth ||
          r.height > kMaxImageHeight ||
          size != kDepthHeader + 2u * static_cast<std::size_t>(r.width) * r.height) {
        return fail("depth record with a bad size");
      }
      r.depth_mm.resize(static_cast<std::size_t>(r.width) * r.height);
      for (std::size_t i = 0; i < r.depth_mm.size(); ++i) {
        r.depth_mm[i] = bebop::get_u16(payload_.data() + kDepthHeader + 2 * i);
      }
      break;
    }
    case static_cast<std::uint16_t>(LogRecordType::Pose): {
      if (size != kPoseSize) return fail("pose record of the wrong size");
      r.type = LogRecordType::Pose;
      PoseRecord& p = r.pose;
      p.t_s = r.t_s;
      p.arrival_s = in.f64();
      p.frame = in.u64();
      for (int i = 0; i < 3; ++i) p.p_w[i] = in.f64();
      const double w = in.f64(), x = in.f64(), y = in.f64(), z = in.f64();
      p.q_wb = Eigen::Quaterniond(w, x, y, z);
      for (int i = 0; i < 3; ++i) p.v_w[i] = in.f64();
      for (int i = 0; i < 9; ++i) p.sigma_p_w(i / 3, i % 3) = in.f64();
      break;
    }
    case static_cast<std::uint16_t>(LogRecordType::Control): {
      if (size != kControlSize) return fail("control record of the wrong size");
      r.type = LogRecordType::Control;
      ControlRecord& c = r.control;
      c.t_s = r.t_s;
      for (int i = 0; i < kStateDim; ++i) c.x[i] = in.f64();
      for (int i = 0; i < kInputDim; ++i) c.u[i] = in.f64();
      c.mode = in.u8();
      c.reason = in.u8();
      c.have_plan = in.u8();
      c.fallback = in.u8();
      c.pcmd_flag = in.u8();
      c.roll = static_cast<std::int8_t>(in.u8());
      c.pitch = static_cast<std::int8_t>(in.u8());
      c.yaw = static_cast<std::int8_t>(in.u8());
      c.gaz = static_cast<std::int8_t>(in.u8());
      c.flying_state = in.u8();
      c.link_lost = in.u8();
      c.dry_run = in.u8();
      c.depth_age_s = in.f64();
      c.pose_age_s = in.f64();
      c.solve_ms = in.f64();
      c.planner_status = static_cast<std::int32_t>(in.u32());
      break;
    }
    case static_cast<std::uint16_t>(LogRecordType::Event):
      if (size < 8) return fail("event record too short");
      r.type = LogRecordType::Event;
      r.text.assign(reinterpret_cast<const char*>(payload_.data()) + 8, size - 8);
      break;
    default: return fail("unknown record type " + std::to_string(type));
  }
  if (!in.ok()) return fail("record shorter than its type");
  offset_ += 8 + static_cast<long>(size);
  return true;
}

}  // namespace dodge::onboard
