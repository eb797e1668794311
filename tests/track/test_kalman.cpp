// The track Kalman filter (kalman.hpp): motion model, innovation and update.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dodge/track/kalman.hpp"
#include "support/symmetric_eigenvalues.hpp"

using namespace dodge;

namespace {
TrackerParams params_default() { return TrackerParams{}; }


Detection detection_at(const Vec3& p, const Vec3& s, double sigma_p, double sigma_s) {
  Detection d;
  d.p_w = p;
  d.size_w = s;
  d.sigma_p_w = Mat3::Identity() * sigma_p * sigma_p;
  d.sigma_s = Mat3::Identity() * sigma_s * sigma_s;
  return d;
}
}  // namespace

TEST_CASE("process noise is the white-acceleration model per axis plus a size random walk") {
  TrackerParams params;
  params.sigma_accel_xy_mps2 = 2.0;
  params.sigma_accel_z_mps2 = 0.5;
  params.sigma_size_rate_mps = 0.1;
  const double dt = 0.1;
  const TrackCovariance q = process_noise(dt, params);
  REQUIRE(q(0, 0) == Approx(4.0 * dt * dt * dt / 3.0));
  REQUIRE(q(0, 3) == Approx(4.0 * dt * dt / 2.0));
  REQUIRE(q(3, 3) == Approx(4.0 * dt));
  REQUIRE(q(2, 2) == Approx(0.25 * dt * dt * dt / 3.0));
  REQUIRE(q(5, 5) == Approx(0.25 * dt));
  REQUIRE(q(6, 6) == Approx(0.01 * dt));
  REQUIRE(q(0, 1) == 0.0);
  REQUIRE(q(0, 6) == 0.0);
  REQUIRE(q == q.transpose());
  REQUIRE(test::min_symmetric_eigenvalue(q) >= 0.0);
}

TEST_CASE("prediction moves the mean at constant velocity and composes over split steps") {
  const TrackerParams params = params_default();
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n01;
  TrackVector x;
  for (int i = 0; i < 9; ++i) x(i) = n01(rng);
  TrackCovariance a = TrackCovariance::Random() * 0.1;
  TrackCovariance P = a * a.transpose() + TrackCovariance::Identity() * 0.01;
  TrackVector x1 = x, x2 = x;
  TrackCovariance P1 = P, P2 = P;
  kalman_predict(0.05, params, x1, P1);
  REQUIRE((x1.segment<3>(kTrackP) - (x.segment<3>(kTrackP) + 0.05 * x.segment<3>(kTrackV))).norm() < 1e-15);
  REQUIRE(x1.tail<6>() == x.tail<6>());
  kalman_predict(0.03, params, x2, P2);
  kalman_predict(0.02, params, x2, P2);
  REQUIRE((x1 - x2).norm() < 1e-14);
  REQUIRE((P1 - P2).norm() < 1e-13);  // F(b)Q(a)F(b)ᵀ + Q(b) = Q(a + b)
  SECTION("a zero step changes nothing, bit for bit") {
    TrackVector x3 = x;
    TrackCovariance P3 = P;
    kalman_predict(0.0, params, x3, P3);
    REQUIRE(x3 == x);
    REQUIRE(P3 == P);
  }
}

TEST_CASE("the innovation gives the Mahalanobis distance and ln det S of eq. 5") {
  TrackVector x = TrackVector::Zero();
  TrackCovariance P = TrackCovariance::Zero();
  MeasurementCovariance R = MeasurementCovariance::Identity() * 4.0;
  MeasurementVector z;
  z << 2, 0, 0, 0, 0, 2;
  Innovation in;
  REQUIRE(compute_innovation(x, P, z, R, in));
  REQUIRE(in.d2 == Approx(2.0));             // (4 + 4) / 4
  REQUIRE(in.log_det_s == Approx(6.0 * std::log(4.0)));
  P(kTrackP, kTrackP) = 1.0;                 // the p block adds to S
  REQUIRE(compute_innovation(x, P, z, R, in));
  REQUIRE(in.d2 == Approx(4.0 / 5.0 + 4.0 / 4.0));
  R(0, 0) = -10.0;                            // not positive definite
  REQUIRE_FALSE(compute_innovation(x, P, z, R, in));
}

TEST_CASE("the update equals the textbook gain and keeps the covariance positive definite") {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n01;
  for (int trial = 0; trial < 50; ++trial) {
    TrackVector x;
    for (int i = 0; i < 9; ++i) x(i) = n01(rng);
    TrackCovariance a = TrackCovariance::Random();
    TrackCovariance P = a * a.transpose() * 0.1 + TrackCovariance::Identity() * 0.01;
    MeasurementVector z;
    for (int i = 0; i < 6; ++i) z(i) = n01(rng);
    Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Random();
    const MeasurementCovariance R = b * b.transpose() * 0.05 + MeasurementCovariance::Identity() * 0.01;
    Eigen::Matrix<double, 6, 9> H = Eigen::Matrix<double, 6, 9>::Zero();
    H.block<3, 3>(0, kTrackP).setIdentity();
    H.block<3, 3>(3, kTrackS).setIdentity();
    const MeasurementCovariance S = H * P * H.transpose() + R;
    const Eigen::Matrix<double, 9, 6> K = P * H.transpose() * S.inverse();
    const TrackVector x_ref = x + K * (z - H * x);
    const TrackCovariance P_ref = (TrackCovariance::Identity() - K * H) * P;

    Innovation in;
    REQUIRE(compute_innovation(x, P, z, R, in));
    TrackVector xu = x;
    TrackCovariance Pu = P;
    kalman_update(in, R, xu, Pu);
    CHECK((xu - x_ref).norm() < 1e-9 * (1.0 + x_ref.norm()));
    CHECK((Pu - P_ref).norm() < 1e-9 * (1.0 + P_ref.norm()));
    CHECK(Pu == Pu.transpose());
    CHECK(test::min_symmetric_eigenvalue(Pu) > 0.0);
    CHECK(test::min_symmetric_eigenvalue(P - Pu) > -1e-12);  // information never hurts
  }
}

TEST_CASE("new tracks start at the measurement with zero velocity and a large velocity covariance") {
  TrackerParams params;
  const Detection d = detection_at(Vec3(1, 2, 3), Vec3(0.4, 0.5, 1.7), 0.2, 0.05);
  TrackVector x;
  TrackCovariance P;
  kalman_initialise(measurement_of(d), measurement_covariance_of(d, params), params, x, P);
  REQUIRE(x.segment<3>(kTrackP) == Vec3(1, 2, 3));
  REQUIRE(x.segment<3>(kTrackV) == Vec3::Zero());
  REQUIRE(x.segment<3>(kTrackS) == Vec3(0.4, 0.5, 1.7));
  REQUIRE(P(kTrackV, kTrackV) == Approx(params.initial_sigma_v_xy_mps * params.initial_sigma_v_xy_mps));
  REQUIRE(P(kTrackV + 2, kTrackV + 2) == Approx(params.initial_sigma_v_z_mps * params.initial_sigma_v_z_mps));
  REQUIRE(P.block<3, 3>(kTrackP, kTrackP) == d.sigma_p_w);
  REQUIRE(test::min_symmetric_eigenvalue(P) > 0.0);
}

TEST_CASE("boxes cut by the image border or the range limit get an inflated size covariance") {
  TrackerParams params;
  Detection d = detection_at(Vec3(1, 2, 3), Vec3(0.4, 0.5, 1.7), 0.2, 0.05);
  const MeasurementCovariance whole = measurement_covariance_of(d, params);
  d.cut.left = true;
  const MeasurementCovariance cut = measurement_covariance_of(d, params);
  REQUIRE(cut.block<3, 3>(0, 0) == whole.block<3, 3>(0, 0));
  REQUIRE(cut(3, 3) == Approx(whole(3, 3) + params.cut_box_size_sigma_m * params.cut_box_size_sigma_m));
  d.cut.left = false;
  d.cut.range_near = true;
  REQUIRE(measurement_covariance_of(d, params) == cut);
}

TEST_CASE("a box cut by the far range limit gets far_cut_vertical_sigma_m on its height only") {
  TrackerParams params;
  params.far_cut_vertical_sigma_m = 0.25;
  Detection d = detection_at(Vec3(3, 4, 1), Vec3(0.4, 0.5, 1.7), 0.2, 0.05);
  const MeasurementCovariance whole = measurement_covariance_of(d, params);
  d.cut.range_far = true;
  MeasurementCovariance extra = measurement_covariance_of(d, params) - whole;
  CHECK(extra(2, 2) == Approx(0.0625));
  extra(2, 2) = 0.0;
  CHECK(extra.block<3, 3>(0, 0).norm() == Approx(0.0).margin(1e-12));
  SECTION("cut at both range limits, or 0: nothing added") {
    d.cut.range_near = true;
    CHECK(measurement_covariance_of(d, params).block<3, 3>(0, 0) == whole.block<3, 3>(0, 0));
    d.cut.range_near = false;
    params.far_cut_vertical_sigma_m = 0.0;
    CHECK(measurement_covariance_of(d, params).block<3, 3>(0, 0) == whole.block<3, 3>(0, 0));
  }
}

TEST_CASE("a side-cut box's lateral axis is left of its yaw, and zero for an uncut box") {
  Detection d = detection_at(Vec3(3, 1, 1), Vec3(0.4, 0.3, 1.7), 0.1, 0.05);
  d.yaw_w = M_PI / 6.0;
  CHECK(side_cut_lateral_axis(d) == Vec3::Zero());
  d.cut.left = true;
  CHECK(side_cut_lateral_axis(d).isApprox(Vec3(-0.5, std::sqrt(3.0) / 2.0, 0.0)));
}

TEST_CASE("side_cut_inner_edge measures a side-cut box as its uncut edge + half the track's "
          "width") {
  TrackerParams params;
  params.side_cut_inner_edge = true;
  // Cut at the image's left: the hidden part lies along +n; visible 0.3 m of a 0.7 m track.
  Detection d = detection_at(Vec3(3, 1, 1), Vec3(0.4, 0.3, 1.7), 0.1, 0.05);
  d.yaw_w = 0.0;
  d.p_b = Vec3(3.0, 0.0, 0.0);
  d.cut.left = true;
  TrackVector x = TrackVector::Zero();
  x(kTrackS + 1) = 0.7;
  MeasurementVector z = measurement_of(d);
  measure_side_cut_inner_edge(d, params, x, z);
  CHECK(z.head<3>().isApprox(Vec3(3.0, 1.2, 1.0)));  // inner edge y = 0.85, + 0.35
  CHECK(z.tail<3>() == d.size_w);
  SECTION("cut at the right: moved the other way") {
    d.cut.left = false;
    d.cut.right = true;
    z = measurement_of(d);
    measure_side_cut_inner_edge(d, params, x, z);
    CHECK(z.head<3>().isApprox(Vec3(3.0, 0.8, 1.0)));
  }
  SECTION("not moved: off, both sides, wider than the track, or nearer than the min depth") {
    MeasurementVector same = measurement_of(d);
    TrackerParams off;
    off.side_cut_inner_edge = false;
    measure_side_cut_inner_edge(d, off, x, same);
    CHECK(same == measurement_of(d));
    Detection both = d;
    both.cut.right = true;
    measure_side_cut_inner_edge(both, params, x, same);
    CHECK(same == measurement_of(d));
    x(kTrackS + 1) = 0.2;
    measure_side_cut_inner_edge(d, params, x, same);
    CHECK(same == measurement_of(d));
    x(kTrackS + 1) = 0.7;
    params.cut_box_shift_min_depth_m = 3.5;
    measure_side_cut_inner_edge(d, params, x, same);
    CHECK(same == measurement_of(d));
  }
}

TEST_CASE("a birth from a side-cut box starts at its inner edge + half cut_birth_width_m") {
  TrackerParams params;  // side_cut_inner_edge on, cut_birth_width_m 0.8
  Detection d = detection_at(Vec3(3, 1, 1), Vec3(0.4, 0.3, 1.7), 0.1, 0.05);
  d.yaw_w = 0.0;
  d.p_b = Vec3(3.0, 0.0, 0.0);
  d.cut.right = true;  // the hidden part lies towards −y
  MeasurementVector z = measurement_of(d);
  bound_cut_birth(d, params, z);
  CHECK(z.head<3>().isApprox(Vec3(3.0, 0.75, 1.0)));  // inner edge y = 1.15, − 0.4
  CHECK(z(4) == Approx(0.8));
  params.side_cut_inner_edge = false;
  z = measurement_of(d);
  bound_cut_birth(d, params, z);
  CHECK(z.head<3>().isApprox(Vec3(3.0, 1.0, 1.0)));
}
