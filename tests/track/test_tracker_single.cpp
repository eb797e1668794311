// One person in view: convergence, accuracy, time handling and input validation.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "track_sim.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

struct RunStats {
  double velocity_error_at_1s = -1.0;
  double position_rmse = 0.0;
  double velocity_rmse = 0.0;
  int samples = 0;
  int track_ids_seen = 0;
  int final_id = -1;
};

// A person 3 m ahead walking across the view (y from +1.2 to −1.2) at 1.2 m/s, 2 s at 60 Hz.
// Errors are accumulated from t = converge_s on.
RunStats walk_across(double sigma_p, double sigma_s, std::uint64_t seed, double converge_s) {
  std::mt19937_64 rng(seed);
  Tracker tracker;
  const Walker w{Vec3(3.0, 1.2, 0.85), Vec3(0.0, -1.2, 0.0)};
  RunStats s;
  double sum_p2 = 0.0, sum_v2 = 0.0;
  int last_id = -1;
  for (int f = 0; f <= 120; ++f) {
    const double t = f * kFrameDt;
    const PoseEstimate pose = camera_pose(t);
    DetectionList dets;
    dets.push_back(make_detection(t, w.at(t), w.size, pose, sigma_p, sigma_s, rng));
    REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
    const int i = nearest_confirmed(tracker.tracks(), w.at(t), 1.0);
    if (i < 0) continue;
    const Track& track = tracker.tracks()[i];
    if (track.id != last_id) {
      ++s.track_ids_seen;
      last_id = track.id;
    }
    const double ev = (track.v_w() - w.v).norm();
    if (f == 60) s.velocity_error_at_1s = ev;
    if (t >= converge_s - 1e-9) {
      sum_p2 += (track.p_w() - w.at(t)).squaredNorm();
      sum_v2 += ev * ev;
      ++s.samples;
    }
  }
  s.final_id = last_id;
  s.position_rmse = std::sqrt(sum_p2 / s.samples);
  s.velocity_rmse = std::sqrt(sum_v2 / s.samples);
  return s;
}

}  // namespace

TEST_CASE("tracker estimates a walking person's velocity from noise-free detections") {
  const RunStats s = walk_across(0.0, 0.0, 1, 1.0);
  INFO("velocity error after 1 s: " << s.velocity_error_at_1s);
  REQUIRE(s.track_ids_seen == 1);
  REQUIRE(s.velocity_error_at_1s >= 0.0);
  REQUIRE(s.velocity_error_at_1s < 0.05);
  REQUIRE(s.position_rmse < 0.02);
}

TEST_CASE("tracker accuracy with detection noise of the paper's size (sigma = 0.2 m)") {
  // 20 seeds, errors after 1 s of convergence (60 frames), 3-D norms.
  double sum_p2 = 0.0, sum_v2 = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const RunStats s = walk_across(0.2, 0.05, seed, 1.0);
    REQUIRE(s.track_ids_seen == 1);
    sum_p2 += s.position_rmse * s.position_rmse * s.samples;
    sum_v2 += s.velocity_rmse * s.velocity_rmse * s.samples;
    n += s.samples;
  }
  const double p_rmse = std::sqrt(sum_p2 / n);
  const double v_rmse = std::sqrt(sum_v2 / n);
  WARN("noisy walk (sigma 0.2 m, 20 seeds): position RMSE " << p_rmse << " m, velocity RMSE "
       << v_rmse << " m/s");
  REQUIRE(p_rmse < 0.15);
  REQUIRE(v_rmse < 0.3);
}

TEST_CASE("tracker handles variable time steps and dropped frames") {
  std::mt19937_64 rng(7);
  Tracker tracker;
  const Walker w{Vec3(3.0, 1.0, 0.85), Vec3(0.0, -1.0, 0.0)};
  double t = 0.0;
  std::uniform_real_distribution<double> jitter(0.5, 3.0);  // 8 ms to 50 ms between frames
  int id = -1;
  while (t < 2.0) {
    const PoseEstimate pose = camera_pose(t);
    DetectionList dets;
    dets.push_back(make_detection(t, w.at(t), w.size, pose, 0.0, 0.0, rng));
    REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
    REQUIRE(std::fabs(tracker.info().t_s - t) == 0.0);
    if (tracker.tracks()[0].confirmed()) {
      if (id < 0) id = tracker.tracks()[0].id;
      REQUIRE(tracker.tracks()[0].id == id);
    }
    t += jitter(rng) * kFrameDt;
  }
  REQUIRE(tracker.tracks().size() == 1);
  REQUIRE((tracker.tracks()[0].v_w() - w.v).norm() < 0.05);
  REQUIRE(tracker.tracks()[0].t_s == tracker.info().t_s);
}

TEST_CASE("a repeated timestamp is a duplicate frame and a backwards one is rejected") {
  std::mt19937_64 rng(3);
  Tracker tracker;
  const Walker w{Vec3(3.0, 0.5, 0.85), Vec3(0.0, -1.0, 0.0)};
  for (int f = 0; f < 30; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    dets.push_back(make_detection(t, w.at(t), w.size, camera_pose(t), 0.2, 0.05, rng));
    REQUIRE(tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
  }
  const double t_last = 29 * kFrameDt;
  const Tracker before = tracker;
  auto same_state = [&](const Tracker& a, const Tracker& b) {
    if (a.tracks().size() != b.tracks().size()) return false;
    for (int i = 0; i < a.tracks().size(); ++i) {
      const Track& x = a.tracks()[i];
      const Track& y = b.tracks()[i];
      if (x.id != y.id || x.status != y.status || x.x != y.x || x.P != y.P || x.hits != y.hits ||
          x.frames != y.frames || x.hit_history != y.hit_history || x.t_s != y.t_s)
        return false;
    }
    return true;
  };

  SECTION("repeated timestamp: Ok, flagged, nothing fused twice") {
    DetectionList dets;
    dets.push_back(make_detection(t_last, w.at(t_last) + Vec3(0.1, 0, 0), w.size,
                                  camera_pose(t_last), 0.0, 0.0, rng));
    REQUIRE(tracker.update(dets, camera_pose(t_last), d435_intrinsics(), kWidth, kHeight) ==
            Status::Ok);
    REQUIRE(tracker.info().repeated_timestamp);
    REQUIRE(tracker.info().frames == before.info().frames);
    REQUIRE(same_state(tracker, before));
    // The next frame proceeds normally and clears the flag.
    const double t = t_last + kFrameDt;
    dets.clear();
    dets.push_back(make_detection(t, w.at(t), w.size, camera_pose(t), 0.0, 0.0, rng));
    REQUIRE(tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
    REQUIRE_FALSE(tracker.info().repeated_timestamp);
    REQUIRE(tracker.info().frames == before.info().frames + 1);
  }
  SECTION("backwards timestamp: InvalidInput, no state change at all") {
    const double t = t_last - 0.001;
    DetectionList dets;
    dets.push_back(make_detection(t, w.at(t), w.size, camera_pose(t), 0.0, 0.0, rng));
    REQUIRE(tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight) ==
            Status::InvalidInput);
    REQUIRE(same_state(tracker, before));
    REQUIRE(tracker.info().frames == before.info().frames);
    REQUIRE(tracker.info().t_s == before.info().t_s);
    REQUIRE(tracker.info().num_matched == before.info().num_matched);
  }
}

TEST_CASE("tracker validates every input and changes nothing on a bad one") {
  std::mt19937_64 rng(5);
  Tracker tracker;
  const Vec3 p(3.0, 0.0, 0.85);
  DetectionList good;
  good.push_back(make_detection(0.0, p, Vec3(0.4, 0.5, 1.7), camera_pose(0.0), 0.0, 0.0, rng));
  REQUIRE(tracker.update(good, camera_pose(0.0), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
  const Track reference = tracker.tracks()[0];
  const double t = kFrameDt;
  DetectionList dets;
  dets.push_back(make_detection(t, p, Vec3(0.4, 0.5, 1.7), camera_pose(t), 0.0, 0.0, rng));
  PoseEstimate pose = camera_pose(t);
  CameraIntrinsics k = d435_intrinsics();
  int width = kWidth, height = kHeight;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  SECTION("NaN position") { dets[0].p_w.x() = nan; }
  SECTION("negative size") { dets[0].size_w.y() = -0.1; }
  SECTION("indefinite position covariance") { dets[0].sigma_p_w(2, 2) = -1.0; }
  SECTION("asymmetric size covariance") { dets[0].sigma_s(0, 1) = 0.5; }
  SECTION("non-finite yaw") { dets[0].yaw_w = nan; }
  SECTION("detection time differs from the frame (pose) time") { dets[0].t_s = t + 0.01; }
  SECTION("non-unit quaternion") { pose.q_wb.coeffs() *= 2.0; }
  SECTION("bad intrinsics") { k.fx = 0.0; }
  SECTION("image size out of range") { width = kMaxImageWidth + 1; }
  SECTION("zero image height") { height = 0; }

  REQUIRE(tracker.update(dets, pose, k, width, height) == Status::InvalidInput);
  REQUIRE(tracker.tracks().size() == 1);
  REQUIRE(tracker.tracks()[0].x == reference.x);
  REQUIRE(tracker.tracks()[0].P == reference.P);
  REQUIRE(tracker.tracks()[0].frames == reference.frames);
  REQUIRE(tracker.info().frames == 1);
}

TEST_CASE("invalid parameters are refused at construction and every call fails") {
  TrackerParams params;
  SECTION("M > N") { params.confirm_hits = 11; }
  SECTION("N > 32") { params.confirm_window = 33; params.confirm_hits = 3; }
  SECTION("inverted hysteresis") { params.dynamic_speed_off_mps = 0.5; }
  SECTION("non-positive gate") { params.gate_chi2 = 0.0; }
  SECTION("K above the MPC capacity") { params.num_relevant = kMaxMpcObstacles + 1; }
  SECTION("NaN noise") { params.sigma_accel_xy_mps2 = std::numeric_limits<double>::quiet_NaN(); }
  Tracker tracker(params);
  REQUIRE(tracker.init_status() == Status::InvalidInput);
  DetectionList none;
  REQUIRE(tracker.update(none, camera_pose(0.0), d435_intrinsics(), kWidth, kHeight) ==
          Status::InvalidInput);
  REQUIRE(tracker.info().frames == 0);
  REQUIRE(validate(TrackerParams{}) == Status::Ok);
}

TEST_CASE("structure-flagged detections are not tracked") {
  std::mt19937_64 rng(2);
  Tracker tracker;
  for (int f = 0; f < 30; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    Detection wall = make_detection(t, Vec3(4.0, 0.0, 1.0), Vec3(0.3, 6.0, 2.5), camera_pose(t),
                                    0.0, 0.0, rng);
    wall.structure = true;
    dets.push_back(wall);
    dets.push_back(make_detection(t, Vec3(2.0, 0.5, 0.85), Vec3(0.4, 0.5, 1.7), camera_pose(t),
                                  0.0, 0.0, rng));
    REQUIRE(tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
    REQUIRE(tracker.info().num_structure_ignored == 1);
  }
  REQUIRE(tracker.tracks().size() == 1);
  REQUIRE(tracker.tracks()[0].p_w().isApprox(Vec3(2.0, 0.5, 0.85), 1e-6));
}

TEST_CASE("static/dynamic label follows the speed with hysteresis") {
  std::mt19937_64 rng(4);
  Tracker tracker;
  // Standing for 1 s, walking at 1 m/s for 1.5 s, standing again for 2 s.
  auto position = [](double t) {
    const double walk = t < 1.0 ? 0.0 : (t < 2.5 ? t - 1.0 : 1.5);
    return Vec3(3.0, 0.8 - walk, 0.85);
  };
  MotionLabel at_1s = MotionLabel::Dynamic, at_2_4s = MotionLabel::Static,
              at_end = MotionLabel::Dynamic;
  for (int f = 0; f <= 270; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    dets.push_back(make_detection(t, position(t), Vec3(0.4, 0.5, 1.7), camera_pose(t), 0.05, 0.02, rng));
    REQUIRE(tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
    REQUIRE(tracker.tracks().size() == 1);
    if (f == 59) at_1s = tracker.tracks()[0].motion;
    if (f == 144) at_2_4s = tracker.tracks()[0].motion;
    if (f == 270) at_end = tracker.tracks()[0].motion;
  }
  REQUIRE(at_1s == MotionLabel::Static);
  REQUIRE(at_2_4s == MotionLabel::Dynamic);
  REQUIRE(at_end == MotionLabel::Static);
  REQUIRE(std::string(to_string(MotionLabel::Dynamic)) == "dynamic");
  REQUIRE(std::string(to_string(TrackStatus::Coasting)) == "coasting");
}
