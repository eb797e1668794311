// Prediction over the MPC horizon (eqs. 8, 9 with erratum 2) and selection of the K closest.
#include <catch2/catch.hpp>
#include <cmath>

#include "dodge/track/kalman.hpp"
#include "dodge/track/predictor.hpp"
#include "dodge/track/selection.hpp"
#include "support/symmetric_eigenvalues.hpp"
#include "track_sim.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

Track make_track(const Vec3& p, const Vec3& v, const Vec3& size, double sigma_p, double sigma_v) {
  Track t;
  t.id = 7;
  t.status = TrackStatus::Confirmed;
  t.motion = MotionLabel::Dynamic;
  t.t_s = 10.0;
  t.x << p, v, size;
  t.P = TrackCovariance::Identity() * 0.01;
  t.P.block<3, 3>(kTrackP, kTrackP) = Mat3::Identity() * sigma_p * sigma_p;
  t.P.block<3, 3>(kTrackV, kTrackV) = Mat3::Identity() * sigma_v * sigma_v;
  t.yaw_w = 0.3;
  return t;
}

// A tracker with one confirmed person walking at v from p0, after 1 s of noise-free frames.
Tracker tracker_with_person(const Vec3& p0, const Vec3& v) {
  std::mt19937_64 rng(1);
  Tracker tracker;
  for (int f = 0; f <= 60; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    dets.push_back(make_detection(t, p0 + v * t, Vec3(0.4, 0.5, 1.7), camera_pose(t), 0.0, 0.0, rng));
    tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight);
  }
  return tracker;
}

}  // namespace

TEST_CASE("prediction follows eq. 8: constant velocity, covariance grows by Sigma_v dt^2 per stage") {
  TrackerParams params;
  const Track track = make_track(Vec3(3, 1, 0.85), Vec3(0.2, -1.2, 0.0), Vec3(0.4, 0.5, 1.7), 0.1, 0.3);
  PredictedObstacle out;
  const double dt = 0.06;
  REQUIRE(predict_obstacle(track, track.t_s, 25, dt, params, out) == Status::Ok);
  REQUIRE(out.id == 7);
  REQUIRE(out.dynamic);
  REQUIRE(out.num_stages == 25);
  REQUIRE(out.dt_s == dt);
  REQUIRE(out.p_w[0] == track.p_w());
  REQUIRE(out.sigma_p_w[0] == track.sigma_p_w());
  const Mat3 sigma_v = track.sigma_v_w();  // σ_v = 0.3 < 0.5: not bounded
  for (int k = 1; k <= 25; ++k) {
    CHECK((out.p_w[k] - (track.p_w() + k * dt * track.v_w())).norm() < 1e-12);
    const Mat3 expected = track.sigma_p_w() + k * dt * dt * sigma_v;  // eq. 8 summed over k
    CHECK((out.sigma_p_w[k] - expected).norm() < 1e-12);
    // Strictly growing (the increment is positive definite).
    CHECK((out.sigma_p_w[k] - out.sigma_p_w[k - 1]).determinant() > 0.0);
  }
  // Eq. 9: semi-axes (√3/2)(l, w, h); yaw: the camera-facing yaw of the last box.
  REQUIRE((out.semi_axes - 0.5 * std::sqrt(3.0) * Vec3(0.4, 0.5, 1.7)).norm() < 1e-12);
  REQUIRE(out.yaw_w == 0.3);
}

TEST_CASE("the velocity covariance used for prediction is bounded (paper IV-B)") {
  TrackerParams params;
  params.max_sigma_v_mps = 0.5;
  Track track = make_track(Vec3(3, 0, 0.85), Vec3(0, -1, 0), Vec3(0.4, 0.5, 1.7), 0.1, 2.0);
  track.P(kTrackV, kTrackV + 1) = track.P(kTrackV + 1, kTrackV) = 1.0;  // correlated, λmax = 5
  PredictedObstacle out;
  REQUIRE(predict_obstacle(track, track.t_s, 10, 0.06, params, out) == Status::Ok);
  const Mat3 increment = (out.sigma_p_w[10] - out.sigma_p_w[9]) / (0.06 * 0.06);
  const Eigen::VectorXd eig = test::symmetric_eigenvalues(increment);
  REQUIRE(eig.maxCoeff() == Approx(0.25).epsilon(1e-9));
  REQUIRE(eig.minCoeff() > 0.0);

  SECTION("the bound keeps the joint (p, v) covariance positive semi-definite") {
    track.P(kTrackP, kTrackV) = track.P(kTrackV, kTrackP) = 0.15;
    const Mat3 t = velocity_bound_transform(track.sigma_v_w(), 0.5);
    Eigen::Matrix<double, 6, 6> joint = track.P.topLeftCorner<6, 6>();
    Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity();
    m.bottomRightCorner<3, 3>() = t;
    joint = m * joint * m.transpose();
    REQUIRE(test::min_symmetric_eigenvalue(joint) > -1e-12);
  }
  SECTION("below the bound nothing changes, bit for bit") {
    REQUIRE(velocity_bound_transform(Mat3::Identity() * 0.01, 0.5) == Mat3::Identity());
  }
}

TEST_CASE("exact Kalman propagation of the position block, the alternative to eq. 8") {
  TrackerParams params;
  params.prediction_covariance = PredictionCovariance::ExactKalman;
  Track track = make_track(Vec3(3, 0, 0.85), Vec3(0, -1, 0), Vec3(0.4, 0.5, 1.7), 0.1, 0.3);
  track.P(kTrackP, kTrackV) = track.P(kTrackV, kTrackP) = 0.004;
  PredictedObstacle out;
  REQUIRE(predict_obstacle(track, track.t_s, 25, 0.06, params, out) == Status::Ok);
  for (int k : {1, 10, 25}) {
    TrackVector x = track.x;
    TrackCovariance P = track.P;
    kalman_predict(k * 0.06, params, x, P);
    CHECK((out.sigma_p_w[k] - P.block<3, 3>(kTrackP, kTrackP)).norm() < 1e-12);
    CHECK((out.p_w[k] - x.segment<3>(kTrackP)).norm() < 1e-12);
  }
  PredictedObstacle paper;
  params.prediction_covariance = PredictionCovariance::PaperEq8;
  REQUIRE(predict_obstacle(track, track.t_s, 25, 0.06, params, paper) == Status::Ok);
  REQUIRE(out.sigma_p_w[25].trace() > paper.sigma_p_w[25].trace());  // t² growth vs k Δt²
}

TEST_CASE("prediction starts from the filter propagated to the requested time") {
  TrackerParams params;
  const Track track = make_track(Vec3(3, 0, 0.85), Vec3(0, -1, 0), Vec3(0.4, 0.5, 1.7), 0.1, 0.3);
  PredictedObstacle later, earlier;
  REQUIRE(predict_obstacle(track, track.t_s + 0.03, 5, 0.06, params, later) == Status::Ok);
  REQUIRE((later.p_w[0] - Vec3(3, -0.03, 0.85)).norm() < 1e-12);
  REQUIRE(later.sigma_p_w[0].trace() > track.sigma_p_w().trace());
  REQUIRE(later.t0_s == track.t_s + 0.03);
  // Slightly behind the last frame (asynchronous MPC): mean extrapolated back, Σ held.
  REQUIRE(predict_obstacle(track, track.t_s - 0.01, 5, 0.06, params, earlier) == Status::Ok);
  REQUIRE((earlier.p_w[0] - Vec3(3, 0.01, 0.85)).norm() < 1e-12);
  REQUIRE(earlier.sigma_p_w[0] == track.sigma_p_w());

  SECTION("invalid horizon or step") {
    PredictedObstacle out;
    REQUIRE(predict_obstacle(track, track.t_s, 0, 0.06, params, out) == Status::InvalidInput);
    REQUIRE(predict_obstacle(track, track.t_s, kMaxHorizon + 1, 0.06, params, out) == Status::InvalidInput);
    REQUIRE(predict_obstacle(track, track.t_s, 5, 0.0, params, out) == Status::InvalidInput);
    REQUIRE(predict_obstacle(track, NAN, 5, 0.06, params, out) == Status::InvalidInput);
  }
}

TEST_CASE("a tracked walker's prediction matches its future path and its covariance grows as eq. 8") {
  const Vec3 p0(3.0, 1.2, 0.85), v(0.0, -1.2, 0.0);
  const Tracker tracker = tracker_with_person(p0, v);
  PredictedTrackList all;
  const double t0 = 1.0;
  REQUIRE(tracker.predict(t0, 25, 0.06, all) == Status::Ok);
  REQUIRE(all.size() == 1);
  const PredictedObstacle& o = all[0];
  for (int k = 0; k <= 25; ++k) CHECK((o.p_w[k] - (p0 + v * (t0 + k * 0.06))).norm() < 0.05);
  const Mat3 step = o.sigma_p_w[1] - o.sigma_p_w[0];
  for (int k = 1; k <= 25; ++k)
    CHECK((o.sigma_p_w[k] - o.sigma_p_w[k - 1] - step).norm() < 1e-12);  // linear in k: eq. 8
  REQUIRE(step.trace() > 0.0);
  REQUIRE(tracker.predict(t0, 0, 0.06, all) == Status::InvalidInput);
  REQUIRE(all.size() == 1);  // untouched
}

TEST_CASE("select_relevant returns the K obstacles closest to the MAV over the horizon") {
  std::mt19937_64 rng(9);
  Tracker tracker;
  // Five standing people at 1.5 .. 4.5 m and one walking toward the MAV from 4.8 m at 1.5 m/s.
  const Vec3 standing[5] = {{2.5, 1.0, 0.85}, {1.5, -1.0, 0.85}, {3.5, 0.5, 0.85},
                            {4.5, -1.5, 0.85}, {2.0, 1.5, 0.85}};
  const Vec3 runner0(4.8, 0.0, 0.85), runner_v(-1.5, 0.0, 0.0);
  for (int f = 0; f <= 30; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    for (const Vec3& p : standing)
      dets.push_back(make_detection(t, p, Vec3(0.4, 0.5, 1.7), camera_pose(t), 0.0, 0.0, rng));
    dets.push_back(make_detection(t, runner0 + runner_v * t, Vec3(0.4, 0.5, 1.7), camera_pose(t), 0.0, 0.0, rng));
    REQUIRE(tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
  }
  REQUIRE(tracker.info().num_confirmed == 6);
  const Vec3 mav(0.0, 0.0, 1.0);
  PredictedObstacleList out;
  REQUIRE(tracker.select_relevant(0.5, 25, 0.06, mav, out) == Status::Ok);  // K = 2 (default)
  REQUIRE(out.size() == 2);
  // The runner reaches the MAV within the horizon: first; then the person at 1.5 m.
  REQUIRE((out[0].p_w[0] - (runner0 + runner_v * 0.5)).norm() < 0.1);
  REQUIRE((out[1].p_w[0] - standing[1]).norm() < 0.1);

  SECTION("K up to the MPC capacity, sorted by clearance") {
    MavPath path;
    path.push_back(mav);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out) == Status::Ok);
    REQUIRE(out.size() == 6);
    for (int i = 1; i < out.size(); ++i)
      REQUIRE(predicted_clearance(out[i - 1], path) <= predicted_clearance(out[i], path));
  }
  SECTION("dynamic only: the static people leave the slots to the runner") {
    MavPath path;
    path.push_back(mav);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out, RelevantTracks::DynamicOnly) ==
            Status::Ok);
    REQUIRE(out.size() == 1);
    REQUIRE((out[0].p_w[0] - (runner0 + runner_v * 0.5)).norm() < 0.1);
    // Static for 0.5 s only: not yet settled for a 1 s age, so they keep their slots.
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out, RelevantTracks::DynamicOnly,
                                    1.0) == Status::Ok);
    REQUIRE(out.size() == 6);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out, RelevantTracks::DynamicOnly,
                                    0.5) == Status::Ok);
    REQUIRE(out.size() == 1);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out, RelevantTracks::All) ==
            Status::Ok);
    REQUIRE(out.size() == 6);
  }
  SECTION("dynamic first: the runner ranks before every settled person, who fill the rest") {
    // Beside the person at (2.0, 1.5): by clearance alone that person comes first.
    MavPath path;
    path.push_back(Vec3(2.0, 1.0, 1.0));
    PredictedObstacleList all;
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, all) == Status::Ok);
    REQUIRE(all.size() == 6);
    REQUIRE((all[0].p_w[0] - standing[4]).norm() < 0.1);
    int runner = -1;
    for (int i = 0; i < all.size(); ++i)
      if ((all[i].p_w[0] - (runner0 + runner_v * 0.5)).norm() < 0.1) runner = i;
    REQUIRE(runner > 0);
    // One slot: the runner.
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 1, out, RelevantTracks::DynamicFirst) ==
            Status::Ok);
    REQUIRE(out.size() == 1);
    REQUIRE(out[0].id == all[runner].id);
    // Every slot: the runner, then the five standing people in their order of clearance.
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out, RelevantTracks::DynamicFirst) ==
            Status::Ok);
    REQUIRE(out.size() == 6);
    REQUIRE(out[0].id == all[runner].id);
    for (int i = 1, j = 0; i < out.size(); ++i, ++j) {
      if (j == runner) ++j;
      REQUIRE(out[i].id == all[j].id);
    }
    // Not settled for a 1 s age: ranked by clearance alone, as with All.
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 8, out, RelevantTracks::DynamicFirst,
                                    1.0) == Status::Ok);
    for (int i = 0; i < out.size(); ++i) REQUIRE(out[i].id == all[i].id);
  }
  SECTION("an excluded track is not ranked: its slot goes to the next one") {
    // K = 2 by clearance: the runner, then the person at 1.5 m; with that person excluded
    // (as the pipeline leaves a wall piece to the map) the next closest takes the slot.
    struct ExcludeNear final : TrackExclusion {
      Vec3 p;
      bool excludes(const Track& track) const override { return (track.p_w() - p).norm() < 0.3; }
    } exclude_person;
    exclude_person.p = standing[1];
    MavPath path;
    path.push_back(mav);
    PredictedObstacleList three;
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 3, three) == Status::Ok);
    REQUIRE(three.size() == 3);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 2, out, RelevantTracks::DynamicFirst, 0.0,
                                    &exclude_person) == Status::Ok);
    REQUIRE(out.size() == 2);
    REQUIRE(out[0].id == three[0].id);  // the runner
    REQUIRE(out[1].id == three[2].id);  // the slot of three[1] (standing[1]) refilled
    REQUIRE((three[1].p_w[0] - standing[1]).norm() < 0.1);
  }
  SECTION("a planned path per stage changes the ranking") {
    MavPath path;  // the MAV flies toward (2.5, 1.0) and beyond: that person becomes relevant
    for (int k = 0; k <= 25; ++k) path.push_back(Vec3(0.1 * k, 0.04 * k, 1.0));
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 1, out) == Status::Ok);
    REQUIRE(out.size() == 1);
    REQUIRE((out[0].p_w[0] - standing[0]).norm() < 0.1);
  }
  SECTION("invalid requests leave the output untouched") {
    MavPath path;
    path.push_back(mav);
    path.push_back(mav);  // neither 1 nor N + 1 positions
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, path, 2, out) == Status::InvalidInput);
    MavPath empty;
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, empty, 2, out) == Status::InvalidInput);
    MavPath one;
    one.push_back(mav);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, one, 0, out) == Status::InvalidInput);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, one, kMaxMpcObstacles + 1, out) == Status::InvalidInput);
    REQUIRE(tracker.select_relevant(0.5, 25, 0.06, Vec3(NAN, 0, 0), out) == Status::InvalidInput);
    REQUIRE(out.size() == 2);
  }
}

TEST_CASE("tentative tracks are neither predicted nor selected; nothing before the first frame") {
  Tracker fresh;
  PredictedTrackList all;
  REQUIRE(fresh.predict(0.0, 25, 0.06, all) == Status::InvalidInput);
  std::mt19937_64 rng(1);
  DetectionList dets;
  dets.push_back(make_detection(0.0, Vec3(2, 0, 0.85), Vec3(0.4, 0.5, 1.7), camera_pose(0.0), 0, 0, rng));
  REQUIRE(fresh.update(dets, camera_pose(0.0), d435_intrinsics(), kWidth, kHeight) == Status::Ok);
  REQUIRE(fresh.predict(0.0, 25, 0.06, all) == Status::Ok);
  REQUIRE(all.empty());
  PredictedObstacleList selected;
  REQUIRE(fresh.select_relevant(0.0, 25, 0.06, Vec3::Zero(), selected) == Status::Ok);
  REQUIRE(selected.empty());
}

TEST_CASE("a coasting track is predicted with the coasting acceleration noise, an updated one not") {
  // Unseen, a person may accelerate as people do (coast_sigma_accel_xy_mps2): the lead to the
  // MPC's t0 adds Q_pp(t) = σ² t³/3 per horizontal axis with σ the coasting density; the
  // vertical axis and an updated track keep the model's σ.
  TrackerParams params;
  params.coast_sigma_accel_xy_mps2 = 1.5;
  const Track updated =
      make_track(Vec3(3, 0, 0.85), Vec3(0, -1, 0), Vec3(0.4, 0.5, 1.7), 0.1, 0.3);
  Track coasting = updated;
  coasting.status = TrackStatus::Coasting;
  coasting.last_matched_t_s = coasting.t_s;  // unseen since its time
  const double lead = 1.2;
  PredictedObstacle a, b;
  REQUIRE(predict_obstacle(updated, updated.t_s + lead, 5, 0.06, params, a) == Status::Ok);
  REQUIRE(predict_obstacle(coasting, coasting.t_s + lead, 5, 0.06, params, b) == Status::Ok);
  const double q_model = params.sigma_accel_xy_mps2 * params.sigma_accel_xy_mps2;
  const double q_coast = params.coast_sigma_accel_xy_mps2 * params.coast_sigma_accel_xy_mps2;
  const double t3 = lead * lead * lead / 3.0;
  for (int axis = 0; axis < 2; ++axis)
    REQUIRE(b.sigma_p_w[0](axis, axis) - a.sigma_p_w[0](axis, axis) ==
            Approx((q_coast - q_model) * t3).epsilon(1e-9));
  REQUIRE(b.sigma_p_w[0](2, 2) == a.sigma_p_w[0](2, 2));
  REQUIRE(b.p_w[0] == a.p_w[0]);  // the mean is the same constant-velocity prediction
  // Unseen for 0.5 s before the track's time too: the whole 1.7 s since the last match counts.
  Track earlier = coasting;
  earlier.last_matched_t_s = coasting.t_s - 0.5;
  PredictedObstacle c;
  REQUIRE(predict_obstacle(earlier, earlier.t_s + lead, 5, 0.06, params, c) == Status::Ok);
  REQUIRE(c.sigma_p_w[0](0, 0) - a.sigma_p_w[0](0, 0) ==
          Approx((q_coast - q_model) * std::pow(lead + 0.5, 3) / 3.0).epsilon(1e-9));
  // The horizon grows from there (eq. 8: Σ_v bounded).
  REQUIRE(b.sigma_p_w[5](0, 0) > b.sigma_p_w[0](0, 0));

  SECTION("off (0): coasting is predicted as an updated track") {
    params.coast_sigma_accel_xy_mps2 = 0.0;
    REQUIRE(predict_obstacle(coasting, coasting.t_s + lead, 5, 0.06, params, b) == Status::Ok);
    REQUIRE(predict_obstacle(updated, updated.t_s + lead, 5, 0.06, params, a) == Status::Ok);
    REQUIRE(b.sigma_p_w[0] == a.sigma_p_w[0]);
  }
  SECTION("a negative density is rejected") {
    params.coast_sigma_accel_xy_mps2 = -1.0;
    REQUIRE(validate(params) == Status::InvalidInput);
  }
}

TEST_CASE("the planner is told the coasting uncertainty; the filter keeps its own") {
  // After 1 s unseen the predicted horizontal position variance handed to the planner has grown
  // by σ_coast² t³/3 beyond the model's (0.72 m² for 1.5 m/s²/√Hz); the track's own P, and
  // with it its association gate, is the same as without coasting noise.
  struct Result {
    double filter_var, predicted_var;
  };
  auto coast = [](double coast_sigma) {
    TrackerParams params;
    params.coast_sigma_accel_xy_mps2 = coast_sigma;
    params.max_coast_in_fov_s = 5.0;  // it vanishes in view; not the subject here
    std::mt19937_64 rng(1);
    Tracker tracker(params);
    const Vec3 p0(3, -1, 0.85), v(0, 1, 0);
    for (int f = 0; f <= 120; ++f) {
      const double t = f * kFrameDt;
      DetectionList dets;
      if (f <= 60)
        dets.push_back(make_detection(t, p0 + v * t, Vec3(0.4, 0.5, 1.7), camera_pose(t), 0.0, 0.0, rng));
      tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight);
    }
    REQUIRE(tracker.tracks().size() == 1);
    REQUIRE(tracker.tracks()[0].status == TrackStatus::Coasting);
    PredictedTrackList predicted;
    REQUIRE(tracker.predict(120 * kFrameDt, 5, 0.06, predicted) == Status::Ok);
    REQUIRE(predicted.size() == 1);
    return Result{tracker.tracks()[0].P(kTrackP + 0, kTrackP + 0), predicted[0].sigma_p_w[0](0, 0)};
  };
  const Result off = coast(0.0), on = coast(1.5);
  REQUIRE(on.filter_var == off.filter_var);
  REQUIRE(on.predicted_var - off.predicted_var ==
          Approx((1.5 * 1.5 - 0.3 * 0.3) / 3.0).epsilon(1e-6));
  REQUIRE(off.predicted_var < 0.1);
}
