// Pose messages and their gate, RealSense bookkeeping (SDK-free), the handoff primitives and
// the binary log.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "bebop_test_support.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/validate.hpp"
#include "executive/handoff.hpp"
#include "log/binary_log.hpp"
#include "pose/pose_message.hpp"
#include "pose/pose_receiver.hpp"
#include "realsense/depth_bookkeeping.hpp"
#include "support/allocation_counter.hpp"

using namespace dodge;
using namespace dodge::onboard;

namespace {

PoseMessage sample_pose(int n = 6) {
  PoseMessage m;
  m.seq = 7;
  m.t_s = 12.5;
  m.p_w = Vec3(1.0, -2.0, 1.5);
  m.q_wb = quaternion_from_euler(EulerZyx{0.1, -0.05, 0.7});
  m.v_w = Vec3(0.5, 0.25, -0.1);
  m.covariance_dim = n;
  m.covariance.setZero();
  for (int i = 0; i < n; ++i) m.covariance(i, i) = 0.01 * (i + 1);
  m.covariance(0, 1) = m.covariance(1, 0) = 0.001;
  return m;
}

std::string temp_path(const char* name) {
  return std::string("/tmp/dodge_test_") + std::to_string(::getpid()) + "_" + name;
}

}  // namespace

TEST_CASE("pose messages round-trip in the documented layout") {
  for (int n : {6, 9}) {
    const PoseMessage m = sample_pose(n);
    std::uint8_t buf[kMaxPoseMessageSize];
    const std::size_t size = encode_pose_message(m, buf, sizeof buf);
    REQUIRE(size == (n == 6 ? 388u : 748u));
    CHECK(std::memcmp(buf, "DPSE", 4) == 0);
    CHECK((buf[4] == 1 && buf[5] == 0 && buf[6] == n && buf[7] == 0));
    double t;
    std::memcpy(&t, buf + 12, 8);
    CHECK(t == 12.5);
    PoseMessage back;
    REQUIRE(decode_pose_message(buf, size, back) == PoseError::None);
    CHECK(back.seq == 7);
    CHECK(back.p_w == m.p_w);
    CHECK(back.v_w == m.v_w);
    CHECK(back.q_wb.coeffs().isApprox(m.q_wb.coeffs(), 1e-15));
    CHECK(back.covariance.topLeftCorner(n, n) == m.covariance.topLeftCorner(n, n));

    const MavState s = to_mav_state(back);
    CHECK(s.x[kPx] == 1.0);
    CHECK(s.x[kVy] == 0.25);
    CHECK(s.x[kPhi] == Approx(0.1));
    CHECK(s.x[kTheta] == Approx(-0.05));
    CHECK(s.x[kPsi] == Approx(0.7));
    CHECK(validate(s) == Status::Ok);
    const PoseEstimate p = to_pose_estimate(back);
    CHECK(p.sigma_p_w(0, 1) == 0.001);
    CHECK(validate(p) == Status::Ok);
  }
}

TEST_CASE("malformed pose messages are rejected with their reason") {
  std::uint8_t buf[kMaxPoseMessageSize + 8];
  PoseMessage m = sample_pose();
  const std::size_t size = encode_pose_message(m, buf, sizeof buf);
  PoseMessage out;
  CHECK(decode_pose_message(buf, size - 1, out) == PoseError::WrongSize);
  CHECK(decode_pose_message(buf, size + 8, out) == PoseError::WrongSize);
  CHECK(decode_pose_message(buf, 10, out) == PoseError::WrongSize);
  CHECK(decode_pose_message(nullptr, 0, out) == PoseError::WrongSize);
  std::uint8_t bad[kMaxPoseMessageSize];
  std::memcpy(bad, buf, size);
  bad[0] = 'X';
  CHECK(decode_pose_message(bad, size, out) == PoseError::BadMagic);
  std::memcpy(bad, buf, size);
  bad[4] = 2;
  CHECK(decode_pose_message(bad, size, out) == PoseError::BadVersion);
  std::memcpy(bad, buf, size);
  bad[6] = 7;
  CHECK(decode_pose_message(bad, size, out) == PoseError::BadDimension);

  const auto reject = [&](PoseMessage bad_msg) {
    std::uint8_t b[kMaxPoseMessageSize];
    const std::size_t n = encode_pose_message(bad_msg, b, sizeof b);
    PoseMessage o;
    return decode_pose_message(b, n, o);
  };
  m = sample_pose();
  m.p_w[1] = std::nan("");
  CHECK(reject(m) == PoseError::NonFinite);
  m = sample_pose();
  m.v_w[2] = INFINITY;
  CHECK(reject(m) == PoseError::NonFinite);
  m = sample_pose();
  m.q_wb.coeffs() *= 1.01;
  CHECK(reject(m) == PoseError::NotUnitQuaternion);
  m = sample_pose();
  m.covariance(0, 0) = -1.0;
  CHECK(reject(m) == PoseError::BadCovariance);
  m = sample_pose();
  m.covariance(0, 2) = 0.5;  // not symmetric
  CHECK(reject(m) == PoseError::BadCovariance);
  // A quaternion within 1e-3 of unit is renormalised.
  m = sample_pose();
  m.q_wb.coeffs() *= 1.0005;
  std::uint8_t b[kMaxPoseMessageSize];
  const std::size_t n = encode_pose_message(m, b, sizeof b);
  REQUIRE(decode_pose_message(b, n, out) == PoseError::None);
  CHECK(std::fabs(out.q_wb.norm() - 1.0) < 1e-12);
}

TEST_CASE("the pose gate rejects out-of-order, stale and future messages") {
  PoseGate gate(PoseGateLimits{0.2, 0.05});
  PoseMessage m = sample_pose();
  m.seq = 10;
  m.t_s = 100.0;
  CHECK(gate.admit(m, 100.01) == PoseError::None);
  CHECK(gate.admit(m, 100.02) == PoseError::OutOfOrder);  // same seq
  m.seq = 9;
  m.t_s = 100.05;
  CHECK(gate.admit(m, 100.06) == PoseError::OutOfOrder);  // seq back
  m.seq = 11;
  m.t_s = 99.9;
  CHECK(gate.admit(m, 100.06) == PoseError::OutOfOrder);  // time back
  m.t_s = 100.1;
  CHECK(gate.admit(m, 100.31) == PoseError::Stale);
  CHECK(gate.admit(m, 100.0) == PoseError::FromFuture);
  CHECK(gate.admit(m, 100.12) == PoseError::None);
  // The sender's counter may wrap: serial-number arithmetic keeps 0 after 0xFFFFFFFF.
  PoseGate wrap;
  const std::uint32_t seqs[] = {0xFFFFFFFEu, 0xFFFFFFFFu, 0u, 1u};
  for (int i = 0; i < 4; ++i) {
    m.seq = seqs[i];
    m.t_s = 200.0 + 0.01 * i;
    CHECK(wrap.admit(m, m.t_s) == PoseError::None);
  }
  m.seq = 0xFFFFFFFFu;
  m.t_s = 201.0;
  CHECK(wrap.admit(m, m.t_s) == PoseError::OutOfOrder);
}

TEST_CASE("the pose receiver admits good messages over UDP and counts the rest") {
  PoseReceiver receiver("127.0.0.1", 0, PoseGateLimits{0.5, 0.05});
  std::string error;
  REQUIRE(receiver.start(error));
  net::Fd tx = net::open_udp("127.0.0.1", 0, error);
  sockaddr_in to{};
  REQUIRE(net::parse_ipv4("127.0.0.1", receiver.port(), to));
  const auto send = [&](const std::uint8_t* b, std::size_t n) {
    ::sendto(tx.get(), b, n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  };
  std::uint8_t buf[kMaxPoseMessageSize];
  PoseMessage m = sample_pose();
  m.seq = 6;
  m.t_s = net::monotonic_s() - 2.0;  // stale
  send(buf, encode_pose_message(m, buf, sizeof buf));
  m.seq = 7;
  m.t_s = net::monotonic_s();
  send(buf, encode_pose_message(m, buf, sizeof buf));
  REQUIRE(test::wait_until([&] { PoseSample s; return receiver.latest(s); }, 2000));
  send(buf, encode_pose_message(m, buf, sizeof buf));  // a repeat
  const std::uint8_t garbage[5] = {1, 2, 3, 4, 5};
  send(garbage, sizeof garbage);
  REQUIRE(test::wait_until([&] { return receiver.rejected_total() == 3; }, 2000));
  CHECK(receiver.rejected(PoseError::OutOfOrder) == 1);
  CHECK(receiver.rejected(PoseError::WrongSize) == 1);
  CHECK(receiver.rejected(PoseError::Stale) == 1);
  PoseSample s;
  REQUIRE(receiver.latest(s));
  CHECK(s.message.seq == 7);
  CHECK(s.count == 1);
  receiver.stop();
}

TEST_CASE("Z16 frames convert to millimetres in the core's view") {
  std::vector<std::uint16_t> raw(10 * 4, 0);  // 8 wide, stride 10
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 8; ++u) raw[v * 10 + u] = static_cast<std::uint16_t>(1000 + 10 * v + u);
  RawDepthFrame r;
  r.data = raw.data();
  r.width = 8;
  r.height = 4;
  r.stride_bytes = 20;
  r.frame_number = 5;
  DepthFrame f;
  SECTION("1 mm units copy") {
    REQUIRE(convert_depth(r, f) == DepthConvertError::None);
    const DepthImageView view = f.view();
    CHECK((view.width == 8 && view.height == 4 && view.stride == 8));
    CHECK(view.at(3, 2) == 1023);
    CHECK(validate(view) == Status::Ok);
  }
  SECTION("other scales are converted, rounded and saturated") {
    r.depth_scale_m = 0.0001;  // 0.1 mm units
    raw[0] = 0;
    raw[1] = 15;
    REQUIRE(convert_depth(r, f) == DepthConvertError::None);
    CHECK(f.pixels[0] == 0);
    CHECK(f.pixels[1] == 2);  // 1.5 mm rounds to 2
    CHECK(f.view().at(3, 2) == 102);
    r.depth_scale_m = 0.01;
    raw[1] = 60000;
    REQUIRE(convert_depth(r, f) == DepthConvertError::None);
    CHECK(f.pixels[1] == 65535);
  }
  SECTION("bad frames leave the buffer alone") {
    RawDepthFrame b = r;
    b.width = 849;
    CHECK(convert_depth(b, f) == DepthConvertError::BadSize);
    b = r;
    b.stride_bytes = 14;
    CHECK(convert_depth(b, f) == DepthConvertError::BadStride);
    b = r;
    b.depth_scale_m = 0;
    CHECK(convert_depth(b, f) == DepthConvertError::BadScale);
    b = r;
    b.data = nullptr;
    CHECK(convert_depth(b, f) == DepthConvertError::NoData);
    CHECK(f.width == 0);
  }
  CameraIntrinsics k;
  CHECK(make_intrinsics(421.0, 421.0, 424.5, 239.5, 848, 480, k));
  CHECK(k.cx == 424.5);
  CHECK_FALSE(make_intrinsics(-1.0, 421.0, 424.5, 239.5, 848, 480, k));
  CHECK_FALSE(make_intrinsics(421.0, 421.0, 900.0, 239.5, 848, 480, k));
  CHECK_FALSE(make_intrinsics(421.0, std::nan(""), 424.5, 239.5, 848, 480, k));
}

TEST_CASE("frame-counter gaps are drops; a restart is not") {
  FrameCounter c;
  CHECK(c.on_frame(100) == 0);
  CHECK(c.on_frame(101) == 0);
  CHECK(c.on_frame(104) == 2);
  CHECK(c.on_frame(105) == 0);
  CHECK(c.on_frame(3) == 0);  // stream restarted
  CHECK(c.on_frame(5) == 1);
  CHECK(c.dropped() == 3);
  CHECK(c.received() == 6);
  CHECK(c.restarts() == 1);
}

TEST_CASE("hardware timestamps map onto the monotonic clock with the lowest latency") {
  TimestampMapper mapper(10, 0.5);
  // Camera clock 1000 s ahead of ours; frames every 1/60 s, latency 5..9 ms.
  const double hw0 = 1'000'000.0;  // ms
  double max_error = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double capture_s = 50.0 + i / 60.0;
    const double latency = 0.005 + 0.004 * ((i * 7) % 5) / 4.0;
    const double t = mapper.to_monotonic(hw0 + i * 1000.0 / 60.0, capture_s + latency);
    if (i >= 5) max_error = std::max(max_error, std::fabs(t - (capture_s + 0.005)));
  }
  CHECK(max_error < 1e-6);  // the 5 ms floor of the latency is the offset's only error
  // A clock jump resynchronises.
  const double t = mapper.to_monotonic(5.0, 60.0);
  CHECK(t == Approx(60.0));
  CHECK(mapper.resyncs() == 1);
}

TEST_CASE("the SPSC ring hands items over in order, drops when full and never allocates") {
  SpscRing<int, 8> ring;
  for (int i = 0; i < 8; ++i) CHECK(ring.push(i));
  CHECK_FALSE(ring.push(99));
  CHECK(ring.dropped() == 1);
  for (int i = 0; i < 8; ++i) {
    REQUIRE(ring.front() != nullptr);
    CHECK(*ring.front() == i);
    ring.pop();
  }
  CHECK(ring.front() == nullptr);

  // Across threads: the consumer sees 0, 1, 2, ... with gaps only where the producer dropped.
  SpscRing<long, 16> r;
  long seen = 0, last = -1;
  bool ordered = true;
  std::thread consumer([&] {
    while (last < 99999) {
      if (const long* v = r.front()) {
        if (*v <= last) ordered = false;
        last = *v;
        ++seen;
        r.pop();
      }
    }
  });
  for (long i = 0; i < 99999; ++i) r.push(i);
  const long dropped = static_cast<long>(r.dropped());
  while (!r.push(99999)) {  // the last one must arrive, so that the consumer stops
  }
  consumer.join();
  CHECK(ordered);
  CHECK(seen + dropped == 100000);

  LatestValue<Vec3> latest;
  Vec3 out;
  CHECK_FALSE(latest.read(out));
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < 100; ++i) {
      latest.publish(Vec3(i, 0, 0));
      latest.read(out);
      ring.push(i);
      ring.pop();
    }
  });
  CHECK(out[0] == 99);
}

TEST_CASE("the binary log reads back what was written, and rejects a truncated file") {
  const std::string path = temp_path("log.bin");
  {
    BinaryLogWriter w;
    std::string error;
    REQUIRE(w.open(path, error));
    std::vector<std::uint16_t> px(6 * 4);
    for (std::size_t i = 0; i < px.size(); ++i) px[i] = static_cast<std::uint16_t>(i * 100);
    DepthImageView view;
    view.data = px.data();
    view.width = 4;
    view.height = 3;
    view.stride = 6;  // a view with padding: only the 4 x 3 pixels are written
    CHECK(w.write_depth(1.5, 42, view, CameraIntrinsics{400, 401, 2, 1.5}));
    PoseRecord p;
    p.t_s = 1.49;
    p.arrival_s = 1.495;
    p.frame = 42;
    p.p_w = Vec3(1, 2, 3);
    p.v_w = Vec3(0.1, 0.2, 0.3);
    p.q_wb = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);
    CHECK(w.write_pose(p));
    ControlRecord c;
    c.t_s = 1.56;
    c.x[kPsi] = 0.3;
    c.u << 0.1, -0.1, 0.2, 0.05;
    c.mode = 2;
    c.reason = 3;
    c.roll = -100;
    c.gaz = 17;
    c.planner_status = -4;
    c.depth_age_s = 0.12;
    CHECK(w.write_control(c));
    EventRecord e;
    e.t_s = 1.6;
    std::snprintf(e.text, sizeof e.text, "depth source ended");
    CHECK(w.write_event(e));
    w.close();
  }
  BinaryLogReader r;
  std::string error;
  REQUIRE(r.open(path, error));
  LogRecord rec;
  REQUIRE(r.next(rec));
  REQUIRE(rec.type == LogRecordType::Depth);
  CHECK((rec.width == 4 && rec.height == 3 && rec.frame == 42 && rec.t_s == 1.5));
  CHECK(rec.intrinsics.fy == 401);
  CHECK(rec.depth_mm[5] == 700);  // row 1, column 1 of the padded source
  REQUIRE(r.next(rec));
  REQUIRE(rec.type == LogRecordType::Pose);
  CHECK(rec.pose.p_w == Vec3(1, 2, 3));
  CHECK(rec.pose.arrival_s == 1.495);
  CHECK(rec.pose.frame == 42);
  CHECK(rec.pose.q_wb.w() == 0.5);
  REQUIRE(r.next(rec));
  REQUIRE(rec.type == LogRecordType::Control);
  CHECK(rec.control.u[1] == -0.1);
  CHECK(rec.control.roll == -100);
  CHECK(rec.control.gaz == 17);
  CHECK(rec.control.planner_status == -4);
  CHECK(rec.control.x[kPsi] == 0.3);
  REQUIRE(r.next(rec));
  REQUIRE(rec.type == LogRecordType::Event);
  CHECK(rec.text == "depth source ended");
  CHECK_FALSE(r.next(rec));
  CHECK(r.error().empty());

  // Cut the file inside the last record.
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::vector<char> bytes(1 << 16);
  const std::size_t n = std::fread(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
  const std::string cut = temp_path("cut.bin");
  f = std::fopen(cut.c_str(), "wb");
  std::fwrite(bytes.data(), 1, n - 5, f);
  std::fclose(f);
  BinaryLogReader r2;
  REQUIRE(r2.open(cut, error));
  int good = 0;
  while (r2.next(rec)) ++good;
  CHECK(good == 3);
  CHECK(r2.error().find("truncated payload") != std::string::npos);
  CHECK(r2.error().find(cut) == 0);
  BinaryLogReader r3;
  CHECK_FALSE(r3.open(temp_path("missing.bin"), error));
  CHECK(error.find("cannot open") != std::string::npos);
  std::remove(path.c_str());
  std::remove(cut.c_str());
}
