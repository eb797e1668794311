#include <catch2/catch.hpp>
#include <cstdint>
#include <limits>
#include <vector>

#include "dodge/validate.hpp"

using namespace dodge;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST_CASE("depth image views are validated") {
  std::vector<std::uint16_t> pixels(kMaxImagePixels + 1000, 0);
  DepthImageView img{pixels.data(), 640, 480, 640, 0.0};
  REQUIRE(validate(img) == Status::Ok);
  SECTION("a padded stride is fine") {
    img.stride = 700;
    REQUIRE(validate(img) == Status::Ok);
  }
  SECTION("null data") {
    img.data = nullptr;
    REQUIRE(validate(img) == Status::InvalidInput);
  }
  SECTION("size over capacity") {
    img.width = kMaxImageWidth + 1;
    img.stride = img.width;
    REQUIRE(validate(img) == Status::InvalidInput);
    img.width = 640;
    img.height = kMaxImageHeight + 1;
    REQUIRE(validate(img) == Status::InvalidInput);
  }
  SECTION("empty image") {
    img.width = 0;
    REQUIRE(validate(img) == Status::InvalidInput);
  }
  SECTION("stride < width") {
    img.stride = 639;
    REQUIRE(validate(img) == Status::InvalidInput);
  }
  SECTION("NaN timestamp") {
    img.t_s = kNaN;
    REQUIRE(validate(img) == Status::InvalidInput);
  }
}

TEST_CASE("camera intrinsics are validated") {
  CameraIntrinsics k{430.0, 430.0, 424.0, 240.0};
  REQUIRE(validate(k) == Status::Ok);
  k.fx = 0.0;
  REQUIRE(validate(k) == Status::InvalidInput);
  k.fx = -430.0;
  REQUIRE(validate(k) == Status::InvalidInput);
  k.fx = 430.0;
  k.cy = kNaN;
  REQUIRE(validate(k) == Status::InvalidInput);
}

TEST_CASE("pose estimates are validated") {
  PoseEstimate pose;
  pose.t_s = 1.0;
  pose.p_w = Vec3(1, 2, 1.2);
  pose.sigma_p_w = Mat3::Identity() * 0.0016;
  REQUIRE(validate(pose) == Status::Ok);
  SECTION("NaN position") {
    pose.p_w.y() = kNaN;
    REQUIRE(validate(pose) == Status::InvalidInput);
  }
  SECTION("non-unit quaternion") {
    pose.q_wb = Eigen::Quaterniond(0.9, 0.0, 0.0, 0.0);
    REQUIRE(validate(pose) == Status::InvalidInput);
  }
  SECTION("non-PD or asymmetric position covariance") {
    pose.sigma_p_w(2, 2) = -1e-3;
    REQUIRE(validate(pose) == Status::InvalidInput);
    pose.sigma_p_w = Mat3::Identity() * 0.0016;
    pose.sigma_p_w(0, 1) = 0.01;
    REQUIRE(validate(pose) == Status::InvalidInput);
  }
  SECTION("the optional full-state covariance is checked only when present") {
    pose.gamma(4, 4) = kNaN;
    REQUIRE(validate(pose) == Status::Ok);
    pose.has_gamma = true;
    REQUIRE(validate(pose) == Status::InvalidInput);
  }
}

TEST_CASE("MAV states and goals are validated") {
  MavState s;
  REQUIRE(validate(s) == Status::Ok);
  s.x[kVy] = std::numeric_limits<double>::infinity();
  REQUIRE(validate(s) == Status::InvalidInput);
  s.x[kVy] = 0.0;
  s.gamma(0, 0) = 0.0;
  REQUIRE(validate(s) == Status::InvalidInput);

  Goal g;
  g.p_w = Vec3(8, 0, 1.2);
  REQUIRE(validate(g) == Status::Ok);
  g.yaw = kNaN;
  REQUIRE(validate(g) == Status::Ok);  // yaw is ignored unless has_yaw
  g.has_yaw = true;
  REQUIRE(validate(g) == Status::InvalidInput);
  g.has_yaw = false;
  g.p_w.z() = kNaN;
  REQUIRE(validate(g) == Status::InvalidInput);
}
