#include <catch2/catch.hpp>
#include <limits>

#include "dodge/math/symmetric.hpp"

using namespace dodge;

TEST_CASE("symmetric-matrix checks") {
  Eigen::Matrix3d a;
  a << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  REQUIRE(is_symmetric(a));
  REQUIRE(is_positive_definite(a));
  REQUIRE(is_covariance(a));

  SECTION("asymmetry beyond the tolerance is rejected") {
    Eigen::Matrix3d b = a;
    b(0, 1) += 1e-6;
    REQUIRE_FALSE(is_symmetric(b));
    REQUIRE_FALSE(is_covariance(b));
    b(0, 1) = a(0, 1) + 1e-12;
    REQUIRE(is_symmetric(b));
  }
  SECTION("indefinite and semi-definite matrices are not covariances") {
    Eigen::Matrix3d c = a;
    c(2, 2) = -1.0;
    REQUIRE(is_symmetric(c));
    REQUIRE_FALSE(is_positive_definite(c));
    const Eigen::Matrix3d rank1 = Eigen::Vector3d(1, 2, 3) * Eigen::Vector3d(1, 2, 3).transpose();
    REQUIRE_FALSE(is_positive_definite(rank1));
    REQUIRE_FALSE(is_covariance(Eigen::Matrix3d(Eigen::Matrix3d::Zero())));
  }
  SECTION("non-finite entries are rejected") {
    Eigen::Matrix3d d = a;
    d(1, 1) = std::numeric_limits<double>::infinity();
    REQUIRE_FALSE(all_finite(d));
    REQUIRE_FALSE(is_symmetric(d));
    d(1, 1) = std::numeric_limits<double>::quiet_NaN();
    REQUIRE_FALSE(is_covariance(d));
  }
  SECTION("tiny but positive covariances are accepted") {
    REQUIRE(is_covariance(Eigen::Matrix3d(Eigen::Matrix3d::Identity() * 1e-12)));
  }
}
