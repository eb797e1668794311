// port::state_from_poses: the MPC state the replay tools build from a recorded pose track.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "dodge/math/angles.hpp"
#include "dodge/port/state_from_poses.hpp"
#include "dodge/validate.hpp"

using namespace dodge;

namespace {

// 1 s of poses every 10 ms: constant velocity, a fixed attitude.
port::PoseTrack straight_flight(const Vec3& v, const Eigen::Quaterniond& q) {
  port::PoseTrack track;
  for (int i = 0; i <= 100; ++i) {
    PoseEstimate p;
    p.t_s = 0.01 * i;
    p.p_w = Vec3(1.0, -2.0, 1.5) + v * p.t_s;
    p.q_wb = q;
    p.sigma_p_w = Mat3::Identity() * 0.0016;
    track.push_back(p);
  }
  return track;
}

}  // namespace

TEST_CASE("state_from_poses: pose, central-difference velocity and the estimator's covariance") {
  const Vec3 v(1.0, 2.0, -0.5);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(0.05, Vec3::UnitY()));
  const port::PoseTrack track = straight_flight(v, q);

  const MavState s = port::state_from_poses(track, 0.5);
  CHECK(s.t_s == 0.5);
  CHECK((s.p_w() - (Vec3(1.0, -2.0, 1.5) + v * 0.5)).norm() < 1e-12);
  CHECK((s.v_w() - v).norm() < 1e-9);
  CHECK(s.x[kPsi] == Approx(0.3).margin(1e-12));
  CHECK(s.x[kTheta] == Approx(0.05).margin(1e-12));
  CHECK(s.x[kPhi] == Approx(0.0).margin(1e-12));
  CHECK(s.gamma.block<3, 3>(kPx, kPx) == Mat3::Identity() * 0.0016);
  CHECK(s.gamma.block<3, 3>(kVx, kVx) == Mat3::Identity() * (0.05 * 0.05));
  CHECK(s.gamma(kPsi, kPsi) == Approx(deg_to_rad(0.5) * deg_to_rad(0.5)));
  CHECK(s.gamma.block<3, 3>(kPx, kVx).isZero());
  CHECK(validate(s) == Status::Ok);

  SECTION("within 50 ms of either end the velocity is zero, not a one-sided guess") {
    CHECK(port::state_from_poses(track, 0.02).v_w().isZero());
    CHECK(port::state_from_poses(track, 0.97).v_w().isZero());
  }
  SECTION("a time the track does not cover throws, naming the track") {
    CHECK_THROWS_AS(port::state_from_poses(track, 1.5), std::runtime_error);
  }
}
