// One person in view: convergence, accuracy, time handling and input validation.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "dodge/track/kalman.hpp"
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
  INFO("noisy walk (sigma 0.2 m, 20 seeds): position RMSE " << p_rmse << " m, velocity RMSE "
       << v_rmse << " m/s");
  // The filter averages the detections: its position error stays below the 0.2 m of one. A
  // velocity error under 0.3 m/s (under a third of the walk's 1 m/s) keeps the MPC's
  // constant-velocity prediction within 0.45 m over its 1.5 s horizon (25 stages of 60 ms).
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

namespace {

// A person 0.8 m wide (the paper's humans) 3 m ahead walks into the view from its left edge at
// 1.2 m/s (−y), camera fixed, noise-free detections of the visible part only: while the box
// touches the left border its centre and width are those of the visible columns (what eqs. 2-3
// measure), so the raw centre moves at about half the person's speed. Returns the velocity and
// position RMSE of the confirmed track over the frames whose box is cut, from 0.15 s after
// the first detection, and the number of such frames.
struct CutStats {
  double velocity_rmse = 0.0;
  double position_rmse = 0.0;
  int samples = 0;
};
CutStats walk_in_from_left(const TrackerParams& params) {
  std::mt19937_64 rng(1);
  Tracker tracker(params);
  const CameraIntrinsics k = d435_intrinsics();
  const double x = 3.0, half_w = 0.4;
  const double border_y = (k.cx + 0.5) * x / k.fx;  // the left image edge (u = −0.5) at depth x
  const double border_bearing = std::atan2(border_y, x);
  const Walker w{Vec3(x, border_y + half_w + 0.05, 0.85), Vec3(0.0, -1.2, 0.0),
                 Vec3(0.4, 2 * half_w, 1.7)};
  const auto u_of = [&](double bearing) { return k.cx - k.fx * std::tan(bearing); };
  CutStats s;
  double sum_v2 = 0.0, sum_p2 = 0.0, first_t = -1.0;
  for (int f = 0; f <= 90; ++f) {
    const double t = f * kFrameDt;
    const PoseEstimate pose = camera_pose(t);
    const Vec3 c = w.at(t);
    // A round person (radius half_w) seen from the camera at the origin: the visible columns
    // span the bearings from its inner edge to the border's, and eq. 2 puts the box at the
    // person's range on their middle bearing, as wide as that span there.
    const double range = std::hypot(c.x(), c.y());
    const double bearing = std::atan2(c.y(), c.x());
    const double inner = bearing - std::asin(half_w / range);
    DetectionList dets;
    bool cut = false;
    if (inner < border_bearing - 0.01) {
      const double outer = std::fmin(bearing + std::asin(half_w / range), border_bearing);
      const double mid = 0.5 * (inner + outer);
      const int u_left = std::max(0, static_cast<int>(std::floor(u_of(outer))));
      cut = u_left <= 1;
      Detection d = make_detection(
          t, Vec3(range * std::cos(mid), range * std::sin(mid), c.z()),
          Vec3(0.4, 2.0 * range * std::sin(0.5 * (outer - inner)), 1.7), pose, 0.0, 0.0, rng);
      d.u_left = u_left;
      d.u_right = static_cast<int>(std::ceil(u_of(inner)));
      d.v_top = 10;
      d.v_bottom = 400;
      d.cut.left = cut;
      dets.push_back(d);
      if (first_t < 0.0) first_t = t;
    }
    REQUIRE(tracker.update(dets, pose, k, kWidth, kHeight) == Status::Ok);
    if (!cut || t < first_t + 0.15 - 1e-9) continue;
    const int i = nearest_confirmed(tracker.tracks(), c, 1.0);
    REQUIRE(i >= 0);
    const Track& track = tracker.tracks()[i];
    sum_v2 += (track.v_w() - w.v).squaredNorm();
    sum_p2 += (track.p_w() - c).squaredNorm();
    ++s.samples;
  }
  s.velocity_rmse = std::sqrt(sum_v2 / s.samples);
  s.position_rmse = std::sqrt(sum_p2 / s.samples);
  return s;
}

}  // namespace

TEST_CASE("a person walking in from the image side: side_cut_inner_edge measures the cut box "
          "as its inner edge + half the track's width",
          "[track]") {
  TrackerParams params;  // side_cut_inner_edge on by default
  const CutStats inner_edge = walk_in_from_left(params);
  params.side_cut_inner_edge = false;  // the raw visible centre
  const CutStats raw = walk_in_from_left(params);
  INFO("inner edge: v RMSE " << inner_edge.velocity_rmse << " m/s, p RMSE "
                             << inner_edge.position_rmse << " m over " << inner_edge.samples
                             << " frames; raw: " << raw.velocity_rmse << " m/s, "
                             << raw.position_rmse << " m");
  REQUIRE(inner_edge.samples >= 20);
  // Position 0.17 -> 0.03 m; the velocity here is the new track's convergence from rest
  // (0.44 m/s either way), so it is not compared.
  CHECK(raw.position_rmse > 4.0 * inner_edge.position_rmse);
  CHECK(inner_edge.position_rmse < 0.06);
}

TEST_CASE("side cut: which image side cuts the box, from the detector's BoxCut", "[track]") {
  Detection d;
  d.u_left = 0;  // the pixels do not matter: the detector's BoxCut does
  d.u_right = 100;
  CHECK(side_cut_of(d.cut) == 0);  // not flagged by the detector
  d.cut.left = true;
  CHECK(side_cut_of(d.cut) == 1);
  d.cut.left = false;
  d.cut.right = true;
  CHECK(side_cut_of(d.cut) == -1);
  d.cut.left = true;
  CHECK(side_cut_of(d.cut) == 0);  // wider than the image: no own edge
  d.cut.left = d.cut.right = false;
  d.cut.bottom = true;
  CHECK(side_cut_of(d.cut) == 0);  // cut at the top or bottom only
}

TEST_CASE("a person whose feet drop out of the image keeps its height and centre (cut extents "
          "are lower bounds; the top edge is the person's)",
          "[track]") {
  std::mt19937_64 rng(3);
  Tracker tracker;
  const Vec3 p(2.0, 0.0, 0.85), size(0.4, 0.8, 1.7);
  const double floor_visible_z = 0.7;  // rows below this are out of the image
  for (int f = 0; f <= 150; ++f) {
    const double t = f * kFrameDt;
    const PoseEstimate pose = camera_pose(t);
    DetectionList dets;
    const bool cut = f > 30;
    const double top = p.z() + 0.5 * size.z();
    const double h = cut ? top - floor_visible_z : size.z();
    Detection d = make_detection(t, Vec3(p.x(), p.y(), top - 0.5 * h), Vec3(size.x(), size.y(), h),
                                 pose, 0.0, 0.0, rng);
    d.u_left = 300;
    d.u_right = 500;
    d.v_top = 20;
    d.v_bottom = cut ? kHeight - 1 : 400;
    d.cut.bottom = cut;
    if (cut) d.sigma_p_w(2, 2) += 0.5 * 0.5;  // the detector's cut_position_sigma_m
    dets.push_back(d);
    REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
  }
  const int i = nearest_confirmed(tracker.tracks(), p, 1.0);
  REQUIRE(i >= 0);
  const Track& track = tracker.tracks()[i];
  INFO("z " << track.p_w().z() << ", h " << track.size().z());
  CHECK(track.size().z() > 1.6);
  CHECK(std::fabs(track.p_w().z() - p.z()) < 0.05);
  CHECK(track.size().y() == Approx(size.y()).margin(0.05));

  SECTION("bound_cut_sizes on its own") {
    TrackerParams params;
    TrackVector x = TrackVector::Zero();
    x.segment<3>(kTrackS) = size;
    Detection c;
    c.size_w = Vec3(0.4, 0.3, 1.0);
    c.p_w = Vec3(2.0, 0.0, 1.2);
    c.cut.left = true;
    c.cut.bottom = true;
    c.u_left = 0;
    c.u_right = 100;
    c.v_top = 30;
    c.v_bottom = kHeight - 1;
    MeasurementVector z = measurement_of(c);
    bound_cut_sizes(c, params, x, z);
    CHECK(z(4) == Approx(0.8));        // width: the track's
    CHECK(z(5) == Approx(1.7));        // height: the track's
    CHECK(z(2) == Approx(1.2 - 0.35)); // centre: top edge 1.7 − 1.7/2
    c.v_top = 0;                       // cut at the top instead, not at a side
    c.v_bottom = 200;
    c.cut.left = c.cut.bottom = false;
    c.cut.top = true;
    z = measurement_of(c);
    bound_cut_sizes(c, params, x, z);
    CHECK(z(4) == Approx(0.3));  // no side cut: the width is measured
    CHECK(z(2) == Approx(1.2 + 0.35));
    c.cut.top = false;
    z = measurement_of(c);
    bound_cut_sizes(c, params, x, z);
    CHECK(z == measurement_of(c));
  }
}

TEST_CASE("a track born from a cut box starts from a person's width and height, not the visible "
          "slice's (lab seed 31)",
          "[track]") {
  std::mt19937_64 rng(5);
  Tracker tracker;
  const PoseEstimate pose = camera_pose(0.0);
  // A person at 1 m, cut at the right and bottom edges: visible 0.11 m wide, 0.8 m high (its
  // top 1.0-1.8 m).
  Detection d = make_detection(0.0, Vec3(1.0, -0.4, 1.4), Vec3(0.3, 0.11, 0.8), pose, 0.0, 0.0,
                               rng);
  d.u_left = 700;
  d.u_right = kWidth - 1;
  d.v_top = 40;
  d.v_bottom = kHeight - 1;
  d.cut.right = true;
  d.cut.bottom = true;
  DetectionList dets;
  dets.push_back(d);
  REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
  REQUIRE(tracker.tracks().size() == 1);
  const Track& track = tracker.tracks()[0];
  CHECK(track.size().y() == Approx(0.8));
  CHECK(track.size().z() == Approx(1.8));
  CHECK(track.p_w().z() == Approx(1.8 - 0.9));  // the top edge is the person's
  CHECK(track.size().x() == Approx(0.3));       // depth is not cut by the image border

  SECTION("an uncut box is born with its own size") {
    Tracker fresh;
    d.cut = BoxCut{};
    d.u_right = 800;
    d.v_bottom = 400;
    dets.clear();
    dets.push_back(d);
    REQUIRE(fresh.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
    CHECK(fresh.tracks()[0].size().y() == Approx(0.11));
    CHECK(fresh.tracks()[0].size().z() == Approx(0.8));
    CHECK(fresh.tracks()[0].p_w().z() == Approx(1.4));
  }
}

TEST_CASE("a far standing person's noisy box centre does not become a velocity (process noise "
          "0.3 m/s^2/sqrt(Hz); 0.7 let the wander in)",
          "[track]") {
  // A person 6 m ahead, standing, detections with 0.1 m white noise per axis (a depth bin at
  // that range), 1.5 s at 60 Hz; every confirmed frame from birth on is scored, young tracks
  // included (the closed loop's largest velocity errors were such tracks).
  const Walker w{Vec3(6.0, 0.5, 0.9), Vec3::Zero()};
  const auto velocity_rmse = [&](const TrackerParams& params) {
    double sum_v2 = 0.0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      std::mt19937_64 rng(seed);
      Tracker tracker(params);
      for (int f = 0; f <= 90; ++f) {
        const double t = f * kFrameDt;
        const PoseEstimate pose = camera_pose(t);
        DetectionList dets;
        dets.push_back(make_detection(t, w.at(t), w.size, pose, 0.1, 0.05, rng));
        REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
        const int i = nearest_confirmed(tracker.tracks(), w.at(t), 1.0);
        if (i < 0) continue;
        sum_v2 += tracker.tracks()[i].v_w().squaredNorm();
        ++n;
      }
    }
    REQUIRE(n > 20 * 60);
    return std::sqrt(sum_v2 / n);
  };
  TrackerParams old_noise;
  old_noise.sigma_accel_xy_mps2 = 0.7;
  old_noise.sigma_accel_z_mps2 = 0.2;
  const double v_default = velocity_rmse(TrackerParams{});
  const double v_old = velocity_rmse(old_noise);
  INFO("standing person at 6 m, sigma 0.1 m: velocity RMSE " << v_default << " m/s (0.7/0.2: "
       << v_old << " m/s)");
  CHECK(v_default < 0.30);
  CHECK(v_default < v_old);  // the reason for the default: less wander than 0.7 / 0.2
}
