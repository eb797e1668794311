// The far-range cut's measurement model (kalman.hpp, bound_cut_sizes) and the manoeuvre
// detector's adaptive process noise (manoeuvre.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "dodge/track/kalman.hpp"
#include "dodge/track/manoeuvre.hpp"
#include "track_sim.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

constexpr double kFarLimit_m = 5.0;  // DetectorParams::far_m

// A person (0.8 m thick, the simulator's walker) whose centre is at range x on the camera's
// axis, as the U-depth detector sees it: front rho_t = x − 0.4 (with noise), back the
// silhouette x + 0.4 or the far limit, whichever is nearer; the box is centred on the visible
// slab and flagged range_far when its back is the limit.
Detection far_person(double t, double x, const PoseEstimate& pose, bool flag_cut,
                     std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double front = x - 0.4 + 0.02 * n01(rng);
  const bool cut = x + 0.4 > kFarLimit_m;
  const double back = cut ? kFarLimit_m : x + 0.4 + 0.02 * n01(rng);
  const Vec3 size(back - front, 0.8, 1.7);
  Detection d = make_detection(t, Vec3(0.5 * (front + back), 0.0, 1.0), size, pose, 0.0, 0.0, rng);
  d.sigma_p_w = Vec3(0.1 * 0.1, 0.03 * 0.03, 0.03 * 0.03).asDiagonal();
  d.u_left = 380;
  d.u_right = 460;
  d.v_top = 100;
  d.v_bottom = 380;
  d.cut.range_far = cut && flag_cut;
  return d;
}

}  // namespace

TEST_CASE("a box cut by the far range limit: its thickness is a lower bound and its centre is "
          "its front + half the track's thickness, along the line of sight",
          "[track]") {
  TrackerParams params;
  TrackVector x = TrackVector::Zero();
  x.segment<3>(kTrackS) = Vec3(0.8, 0.8, 1.7);
  Detection d;
  d.p_w = Vec3(4.0, 3.0, 1.0);
  d.size_w = Vec3(0.3, 0.7, 1.7);
  d.yaw_w = std::atan2(3.0, 4.0);  // the line of sight (0.8, 0.6) from the camera at the origin
  d.u_left = 300;
  d.u_right = 400;
  d.v_top = 50;
  d.v_bottom = 400;
  const MeasurementVector visible = measurement_of(d);
  MeasurementVector z = visible;
  bound_cut_sizes(d, params, x, z);
  CHECK(z == visible);  // not flagged: measured as it is

  d.cut.range_far = true;
  z = visible;
  bound_cut_sizes(d, params, x, z);
  CHECK(z(3) == Approx(0.8));               // the track's thickness
  CHECK(z(0) == Approx(4.0 + 0.25 * 0.8));  // moved ½(0.8 − 0.3) = 0.25 m along (0.8, 0.6)
  CHECK(z(1) == Approx(3.0 + 0.25 * 0.6));
  CHECK(z(2) == visible(2));
  CHECK(z(4) == visible(4));  // width and height are not cut by the range limit
  CHECK(z(5) == visible(5));

  SECTION("far_cut_model off: measured as it is") {
    params.far_cut_model = false;
    z = visible;
    bound_cut_sizes(d, params, x, z);
    CHECK(z == visible);
  }
  SECTION("a visible slab thicker than the track's is measured as it is") {
    x(kTrackS) = 0.2;
    z = visible;
    bound_cut_sizes(d, params, x, z);
    CHECK(z == visible);
  }
  SECTION("cut at both range limits: no own edge, nothing moves") {
    d.cut.range_near = true;
    z = visible;
    bound_cut_sizes(d, params, x, z);
    CHECK(z == visible);
  }
  SECTION("a birth from a far-cut box starts from cut_birth_thickness_m") {
    z = visible;
    bound_cut_birth(d, params, z);
    CHECK(z(3) == Approx(params.cut_birth_thickness_m));
    CHECK(z(0) == Approx(4.0 + 0.5 * (params.cut_birth_thickness_m - 0.3) * 0.8));
  }
}

TEST_CASE("a person walking towards the camera through the far range limit: the velocity is "
          "the person's, not the visible slab's half speed (lab's far walker)",
          "[track]") {
  // From 5.3 m (front at 4.9 m, one bin in range) to 4.0 m at 1 m/s; scored while the box is
  // cut (centre beyond 4.6 m). Without the cut flag (the tracker before the far-cut model) the
  // visible slab's centre moves at 0.5 m/s.
  const auto velocity_rmse = [](bool flag_cut) {
    double sum_v2 = 0.0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      std::mt19937_64 rng(seed);
      Tracker tracker;
      for (int f = 0; f <= 78; ++f) {
        const double t = f * kFrameDt;
        const double x = 5.3 - 1.0 * t;
        const PoseEstimate pose = camera_pose(t);
        DetectionList dets;
        dets.push_back(far_person(t, x, pose, flag_cut, rng));
        REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
        const int i = nearest_confirmed(tracker.tracks(), Vec3(x, 0.0, 1.0), 1.0);
        if (i < 0 || x < 4.6) continue;
        sum_v2 += (tracker.tracks()[i].v_w() - Vec3(-1.0, 0.0, 0.0)).squaredNorm();
        ++n;
      }
    }
    REQUIRE(n > 10 * 20);
    return std::sqrt(sum_v2 / n);
  };
  const double with_model = velocity_rmse(true);
  const double without = velocity_rmse(false);
  INFO("velocity RMSE while cut: " << with_model << " m/s with the far-cut model, " << without
                                   << " m/s without");
  CHECK(with_model < 0.35);
  CHECK(without > 1.5 * with_model);
}

TEST_CASE("a person standing at the far range limit: the visible slab's growth, depth noise "
          "included, does not move the track (cut_birth_thickness_m)",
          "[track]") {
  // Lab seed 1's far walker standing at ~5.2 m depth: its front holds at ~4.9 m while the
  // visible slab, widened by the depth noise at the limit (~0.1 m there), grows from 0.7 to
  // 1.15 m as more of the person comes into the range. A track born 0.8 m thick took each
  // thicker slab as its new lower bound and moved its centre (front + half that) away at up to
  // 1.3 m/s; born as thick as a person looks there, it stays.
  const auto speed_rmse = [](double birth_thickness) {
    TrackerParams params;
    params.cut_birth_thickness_m = birth_thickness;
    double sum_v2 = 0.0;
    int n = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> n01(0.0, 1.0);
      Tracker tracker(params);
      for (int f = 0; f <= 36; ++f) {
        const double t = f * kFrameDt;
        const PoseEstimate pose = camera_pose(t);
        const double front = 4.9 + 0.02 * n01(rng);
        const double visible = 0.7 + 0.45 * std::min(1.0, t / 0.4) + 0.03 * n01(rng);
        Detection d = make_detection(t, Vec3(front + 0.5 * visible, 0.0, 1.0),
                                     Vec3(visible, 0.8, 1.7), pose, 0.0, 0.0, rng);
        d.sigma_p_w = Vec3(0.1 * 0.1, 0.03 * 0.03, 0.03 * 0.03).asDiagonal();
        d.u_left = 380;
        d.u_right = 460;
        d.v_top = 100;
        d.v_bottom = 380;
        d.cut.range_far = true;
        DetectionList dets;
        dets.push_back(d);
        REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
        const int i = nearest_confirmed(tracker.tracks(), Vec3(5.3, 0.0, 1.0), 1.0);
        if (i < 0) continue;
        sum_v2 += tracker.tracks()[i].v_w().head<2>().squaredNorm();
        ++n;
      }
    }
    REQUIRE(n > 10 * 20);
    return std::sqrt(sum_v2 / n);
  };
  const double with_default = speed_rmse(TrackerParams{}.cut_birth_thickness_m);
  const double born_thin = speed_rmse(0.8);
  INFO("speed RMSE of the standing person: " << with_default << " m/s born "
                                             << TrackerParams{}.cut_birth_thickness_m
                                             << " m thick, " << born_thin << " m/s born 0.8 m");
  CHECK(with_default < 0.15);
  CHECK(born_thin > 2.0 * with_default);
}

TEST_CASE("the horizontal normalised innovation is the 2-D Mahalanobis distance") {
  TrackVector x = TrackVector::Zero();
  TrackCovariance P = TrackCovariance::Identity() * 0.01;
  MeasurementVector z = MeasurementVector::Zero();
  z(0) = 0.3;   // ν_x
  z(1) = -0.4;  // ν_y
  z(2) = 5.0;   // a vertical innovation does not count
  z(4) = 1.0;   // nor a size one
  const MeasurementCovariance R = MeasurementCovariance::Identity() * 0.04;
  Innovation in;
  REQUIRE(compute_innovation(x, P, z, R, in));
  CHECK(in.d2_xy == Approx((0.09 + 0.16) / 0.05));
  CHECK(in.d2 > in.d2_xy);
}

TEST_CASE("manoeuvre detector: the averaged innovation switches the process noise, with "
          "hysteresis",
          "[track]") {
  TrackerParams params;
  params.manoeuvre_sigma_accel_xy_mps2 = 3.0;
  params.manoeuvre_nis_on = 6.0;
  params.manoeuvre_nis_off = 3.0;
  params.manoeuvre_nis_time_s = 0.1;
  params.manoeuvre_sigma_v_mps = 1.0;
  Track t;
  CHECK(sigma_accel_xy_of(t, params) == params.sigma_accel_xy_mps2);
  // The model holding (d² = 2, its mean): never switches.
  for (int f = 0; f < 600; ++f) manoeuvre_book(2.0, kFrameDt, params, t);
  CHECK_FALSE(t.manoeuvring);
  CHECK(t.nis_xy_avg == Approx(2.0));
  // One outlier frame is averaged away: d² = 20 once lifts the average to
  // 2 + (1 − e^{−1/6}) · 18 ≈ 4.8 < 6.
  manoeuvre_book(20.0, kFrameDt, params, t);
  CHECK_FALSE(t.manoeuvring);
  // A run of large innovations switches it on ...
  int frames_on = 0, onsets = 0;
  while (!t.manoeuvring && frames_on < 60) {
    onsets += manoeuvre_book(20.0, kFrameDt, params, t) ? 1 : 0;
    ++frames_on;
  }
  CHECK(t.manoeuvring);
  CHECK(onsets == 1);  // the switch frame reports the onset, once
  CHECK_FALSE(manoeuvre_book(20.0, kFrameDt, params, t));
  CHECK(frames_on <= 4);
  CHECK(sigma_accel_xy_of(t, params) == 3.0);
  // ... and it stays on between the thresholds, off below the lower one.
  while (t.nis_xy_avg > 4.0) manoeuvre_book(2.0, kFrameDt, params, t);
  CHECK(t.manoeuvring);
  for (int f = 0; f < 60; ++f) manoeuvre_book(2.0, kFrameDt, params, t);
  CHECK_FALSE(t.manoeuvring);

  SECTION("the onset's covariance reset adds σ_v² to the horizontal velocity variances only") {
    TrackCovariance P = TrackCovariance::Identity() * 0.01;
    P(kTrackV, kTrackP) = P(kTrackP, kTrackV) = 0.002;
    const TrackCovariance before = P;
    inflate_for_manoeuvre(params, P);
    TrackCovariance expected = before;
    expected(kTrackV, kTrackV) += 1.0;
    expected(kTrackV + 1, kTrackV + 1) += 1.0;
    CHECK(P == expected);
  }
  SECTION("off (manoeuvre_sigma_accel_xy_mps2 = 0): nothing is booked") {
    params.manoeuvre_sigma_accel_xy_mps2 = 0.0;
    Track u;
    for (int f = 0; f < 10; ++f) manoeuvre_book(50.0, kFrameDt, params, u);
    CHECK_FALSE(u.manoeuvring);
    CHECK(u.nis_xy_avg == 0.0);
    CHECK(sigma_accel_xy_of(u, params) == params.sigma_accel_xy_mps2);
  }
}

TEST_CASE("a person reversing in view every 2 s (corridor's crossing walker): the velocity "
          "follows the reversal with the manoeuvre detector",
          "[track]") {
  // 3 m ahead, y between −1.2 and +1.2 m at 1.2 m/s, reversing instantly as the simulator's
  // walkers do; detections with 3 cm noise. Scored within 0.5 s after each reversal.
  const auto reversal_rmse = [](const TrackerParams& params, double& steady_rmse, int& ids) {
    double sum_v2 = 0.0, sum_steady = 0.0;
    int n = 0, n_steady = 0, last_id = -1;
    ids = 0;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      std::mt19937_64 rng(seed);
      Tracker tracker(params);
      last_id = -1;
      for (int f = 0; f <= 6 * 60; ++f) {
        const double t = f * kFrameDt;
        const double phase = std::fmod(t, 4.0);
        const double y = phase < 2.0 ? -1.2 + 1.2 * phase : 1.2 - 1.2 * (phase - 2.0);
        const Vec3 v(0.0, phase < 2.0 ? 1.2 : -1.2, 0.0);
        const Vec3 p(3.0, y, 0.85);
        const PoseEstimate pose = camera_pose(t);
        DetectionList dets;
        dets.push_back(make_detection(t, p, Vec3(0.4, 0.5, 1.7), pose, 0.03, 0.03, rng));
        REQUIRE(tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight) == Status::Ok);
        const int i = nearest_confirmed(tracker.tracks(), p, 1.0);
        if (i < 0 || t < 1.0) continue;
        if (tracker.tracks()[i].id != last_id) {
          last_id = tracker.tracks()[i].id;
          ++ids;
        }
        const double e2 = (tracker.tracks()[i].v_w() - v).squaredNorm();
        if (std::fmod(phase, 2.0) < 0.5) {
          sum_v2 += e2;
          ++n;
        } else if (std::fmod(phase, 2.0) > 1.0) {
          sum_steady += e2;
          ++n_steady;
        }
      }
    }
    REQUIRE(n > 10 * 60);
    steady_rmse = std::sqrt(sum_steady / n_steady);
    return std::sqrt(sum_v2 / n);
  };
  TrackerParams on;
  on.manoeuvre_sigma_accel_xy_mps2 = 1.0;
  on.manoeuvre_nis_on = 4.0;
  on.manoeuvre_nis_off = 2.4;
  on.manoeuvre_nis_time_s = 0.05;
  on.manoeuvre_sigma_v_mps = 1.0;
  TrackerParams off = on;
  off.manoeuvre_sigma_accel_xy_mps2 = 0.0;
  double steady_on = 0.0, steady_off = 0.0;
  int ids_on = 0, ids_off = 0;
  const double rmse_on = reversal_rmse(on, steady_on, ids_on);
  const double rmse_off = reversal_rmse(off, steady_off, ids_off);
  INFO("within 0.5 s of a reversal: " << rmse_on << " m/s with the detector, " << rmse_off
       << " m/s without; steady walking " << steady_on << " / " << steady_off
       << " m/s; tracks scored " << ids_on << " / " << ids_off << " (10 runs)");
  // Without it the χ² gate closes ~5 frames after each reversal and a track is born at v = 0.
  CHECK(ids_off >= 10 * 3);
  CHECK(ids_on <= 10 + 3);
  CHECK(rmse_on < 1.15);
  CHECK(rmse_off > 1.25 * rmse_on);
  CHECK(steady_on < 0.25);  // the price: a reset now and then on noise
}
