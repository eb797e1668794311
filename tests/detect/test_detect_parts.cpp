// The detector's parts: depth bins, the perspective-corrected eq. 2, eq. 4 with erratum 1,
// the uncertainty model.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "dodge/detect/depth_bins.hpp"
#include "dodge/detect/detection_uncertainty.hpp"
#include "dodge/detect/ground_filter.hpp"
#include "dodge/detect/obstacle_box.hpp"
#include "dodge/detect/u_depth_map.hpp"
#include "dodge/detect/world_transform.hpp"
#include "scenario.hpp"
#include "support/symmetric_eigenvalues.hpp"

using namespace dodge;
using namespace dodge::test;

TEST_CASE("depth bins: uniform 0.1 m from 0.3 to 5 m, and d^2-growing bins on request") {
  auto bins = std::make_unique<DepthBins>();
  DetectorParams p;
  REQUIRE(bins->configure(p) == Status::Ok);
  CHECK(bins->count() == 47);
  CHECK(bins->bin_of_mm(0) == DepthBins::kOutside);
  CHECK(bins->bin_of_mm(299) == DepthBins::kOutside);
  CHECK(bins->bin_of_mm(300) == 0);
  CHECK(bins->bin_of_mm(399) == 0);
  CHECK(bins->bin_of_mm(400) == 1);
  CHECK(bins->bin_of_mm(4999) == 46);
  CHECK(bins->bin_of_mm(5000) == DepthBins::kOutside);
  CHECK(bins->bin_of_mm(65535) == DepthBins::kOutside);
  p.bin_growth_per_m = 0.01;
  REQUIRE(bins->configure(p) == Status::Ok);
  CHECK(bins->count() < 47);
  CHECK(bins->upper_m(bins->count() - 1) == 5.0);
  CHECK(bins->upper_m(bins->count() - 2) - bins->lower_m(bins->count() - 2) > 0.2);
  p.bin_size_m = 0.01;
  p.bin_growth_per_m = 0.0;
  CHECK(bins->configure(p) == Status::InvalidInput);  // 470 bins > kMaxDepthBins
  CHECK(bins->count() < 47);                         // unchanged
}

TEST_CASE("depth bins: the cell table is the bin table with the spare cell (count()) for no bin") {
  auto bins = std::make_unique<DepthBins>();
  REQUIRE(bins->configure(DetectorParams{}) == Status::Ok);
  for (int mm = 0; mm < 65536; ++mm) {
    const std::uint8_t b = bins->bin_of_mm(static_cast<std::uint16_t>(mm));
    const int expected = b == DepthBins::kOutside ? bins->count() : b;
    if (bins->cell_table()[mm] != expected) FAIL("depth " << mm << " mm");
  }
}

// UDepthMap::build against a per-pixel reference of eq. 1: each pixel's bin (none when out of
// range or, in the rows where the ground filter applies, ground), counted per column group,
// and the POI and candidate cells from the thresholds as doubles.
TEST_CASE("U-map: every column group, a partial last group, level and rolled, as the reference") {
  const int group = GENERATE(1, 2, 4, 8);
  const double roll = deg_to_rad(GENERATE(0.0, 6.0));
  const int width = GENERATE(848, 845);  // 845: a partial last group for 2, 4 and 8
  sim::Scene scene;
  scene.add_room(-2.0, 6.5, -3.5, 3.5, 3.0);
  add_person(scene, Placement{2.0, 0.2});
  add_person(scene, Placement{3.5, -0.3});
  const PoseEstimate pose = camera_pose(roll, 0.05);
  const auto frame = render_frame(scene, d435_848x480(), 848, 480, pose, true);
  DepthImageView view = frame->image.view();
  view.width = width;  // a crop: stride 848
  DetectorParams params;
  params.column_group = group;
  auto bins = std::make_unique<DepthBins>();
  REQUIRE(bins->configure(params) == Status::Ok);
  auto ground = std::make_unique<GroundFilter>();
  ground->configure(pose, frame->intrinsics, width, 480, params);
  auto map = std::make_unique<UDepthMap>();
  map->build(view, *bins, *ground, params, frame->intrinsics.fx);

  const int nb = bins->count(), columns = (width + group - 1) / group;
  REQUIRE(map->columns() == columns);
  std::vector<int> counts(static_cast<std::size_t>(columns * nb), 0);
  double max_t = 0.0, min_t = 0.0;
  for (int u = 0; u < width; ++u) {
    max_t = std::max(max_t, ground->column_terms()[u]);
    min_t = std::min(min_t, ground->column_terms()[u]);
  }
  long mismatched_bins = 0, in_range = 0, ground_pixels = 0;
  for (int v = 0; v < 480; ++v) {
    const double row = ground->row_term(v);
    const bool test = row + max_t < 0.0 && bins->last_mm() * (row + min_t) < ground->threshold_mm();
    for (int u = 0; u < width; ++u) {
      const std::uint16_t mm = view.at(u, v);
      int b = bins->bin_of_mm(mm) == DepthBins::kOutside ? nb : bins->bin_of_mm(mm);
      if (test && b < nb && mm * (row + ground->column_terms()[u]) < ground->threshold_mm()) {
        b = nb;
        ++ground_pixels;
      }
      mismatched_bins += map->pixel_bins_row(v)[u] != b;
      if (b < nb) {
        ++counts[static_cast<std::size_t>((u / group) * nb + b)];
        ++in_range;
      }
    }
  }
  CHECK(ground_pixels > 10000);  // the floor is in view
  CHECK(mismatched_bins == 0);
  CHECK(map->pixels_in_range() == in_range);
  long mismatched_cells = 0;
  int poi = 0;
  for (int c = 0; c < columns; ++c)
    for (int b = 0; b < nb; ++b) {
      const int n = counts[static_cast<std::size_t>(c * nb + b)];
      const double t = map->poi_threshold(b);
      mismatched_cells += map->count(c, b) != n;
      mismatched_cells += map->is_poi(c, b) != (n > t);
      mismatched_cells += map->is_candidate(c, b) != (n > params.candidate_fraction * t);
      poi += n > t;
    }
  CHECK(mismatched_cells == 0);
  CHECK(map->poi_cells() == poi);
  CHECK(poi > 0);
}

TEST_CASE("eq. 2, perspective-corrected: a round obstacle's centre from its front and silhouette") {
  const CameraIntrinsics k = d435_848x480();
  const double r = 0.4;
  const double rho = GENERATE(1.0, 2.0, 3.0, 5.0);
  const double bearing = deg_to_rad(GENERATE(0.0, 20.0, -35.0));
  // Exact front and tangent ranges, and the columns of the tangent rays.
  RangeExtent e{rho - r, std::sqrt(rho * rho - r * r)};
  const double alpha = std::asin(r / rho);
  const double u_left = k.cx - k.fx * std::tan(bearing + alpha) + 0.5;
  const double u_right = k.cx - k.fx * std::tan(bearing - alpha) - 0.5;
  const HorizontalBox box = horizontal_box(e, static_cast<int>(std::lround(u_left)),
                                           static_cast<int>(std::lround(u_right)), k);
  INFO("range " << rho << " bearing " << bearing);
  CHECK(box.range_m == Approx(rho).margin(1e-9));
  CHECK(box.thickness_m == Approx(2 * r).margin(1e-9));
  CHECK(box.x_m == Approx(rho * std::cos(bearing)).margin(0.01));
  CHECK(box.y_m == Approx(rho * std::sin(bearing)).margin(0.01));
  CHECK(box.width_m == Approx(2 * r).margin(0.02));  // pixel rounding of the columns
  // Far away it is the paper's eq. 2: x = d_b, l = 2 (d_b - d_t).
  const HorizontalBox far = horizontal_box(RangeExtent{100.0, 100.2}, 424, 424, k);
  CHECK(far.x_m == Approx(100.2).margin(1e-3));
  CHECK(far.thickness_m == Approx(0.4).margin(1e-3));
}

TEST_CASE("eq. 4 with erratum 1: world position, covariance R S R^T + S_W, size compensation") {
  Detection d;
  d.p_b = Vec3(3.0, 0.0, 0.0);
  d.size_b = Vec3(0.8, 0.8, 1.8);
  Mat3 sigma_b = Vec3(0.04, 0.01, 0.0025).asDiagonal();
  Mat3 sigma_s = Vec3(0.01, 0.004, 0.009).asDiagonal();
  SECTION("yaw 90 degrees: body x is world y, the variances swap") {
    PoseEstimate pose = camera_pose(0.0, 0.0, kPi / 2.0, Vec3(1.0, 2.0, 1.2));
    to_world(sigma_b, sigma_s, pose, d);
    CHECK((d.p_w - Vec3(1.0, 5.0, 1.2)).norm() < 1e-12);
    CHECK(d.sigma_p_w(1, 1) == Approx(0.04 + 1e-4));
    CHECK(d.sigma_p_w(0, 0) == Approx(0.01 + 1e-4));
    CHECK(d.sigma_p_w(2, 2) == Approx(0.0025 + 1e-4));
    CHECK(d.yaw_w == Approx(kPi / 2.0));
    CHECK((d.size_w - d.size_b).norm() < 1e-12);  // no pitch or roll: no compensation
  }
  SECTION("pitch and roll: R_s = diag(cos theta, cos phi, 1 / (cos theta cos phi))") {
    const double roll = deg_to_rad(10.0), pitch = deg_to_rad(-8.0);
    PoseEstimate pose = camera_pose(roll, pitch, 0.3);
    to_world(sigma_b, sigma_s, pose, d);
    CHECK(d.size_w.x() == Approx(0.8 * std::cos(pitch)));
    CHECK(d.size_w.y() == Approx(0.8 * std::cos(roll)));
    CHECK(d.size_w.z() == Approx(1.8 / (std::cos(pitch) * std::cos(roll))));
    CHECK(d.sigma_s(2, 2) == Approx(0.009 / std::pow(std::cos(pitch) * std::cos(roll), 2)));
    const Mat3 r = pose.q_wb.toRotationMatrix();
    CHECK((d.sigma_p_w - (r * sigma_b * r.transpose() + pose.sigma_p_w)).norm() < 1e-15);
  }
}

TEST_CASE("uncertainty model: grows as d^2 beyond its floor and is symmetric positive definite") {
  const CameraIntrinsics k = d435_848x480();
  DetectorParams p;
  const Mat3 near = position_covariance_b(Vec3(1.0, 0.2, 0.0), k, p);
  const Mat3 far = position_covariance_b(Vec3(5.0, 1.0, 0.0), k, p);
  CHECK(std::sqrt(near(0, 0)) == Approx(std::hypot(0.05, 0.08 / (430 * 0.05))).epsilon(0.01));
  CHECK(std::sqrt(far(0, 0)) == Approx(std::hypot(0.05, 25 * 0.08 / (430 * 0.05))).epsilon(0.01));
  for (const Mat3& s : {near, far, size_covariance_b(Vec3(4.0, 0, 0), k, p)}) {
    CHECK((s - s.transpose()).norm() == 0.0);
    CHECK(test::min_symmetric_eigenvalue(s) > 0.0);
  }
  // The depth error moves the point along its line of sight: off axis it couples x and y.
  CHECK(far(0, 1) > 0.0);
}

TEST_CASE("uncertainty covers the measured error of noisy detections", "[property]") {
  const CameraIntrinsics k = d435_848x480();
  auto detector = std::make_unique<UDepthDetector>();
  int checked = 0;
  for (double range : {1.5, 3.0, 4.5})
    for (double frac : {-0.8, 0.0, 0.6}) {
      sim::Scene scene;
      add_far_room(scene);
      const Placement place{range, frac * max_bearing_rad(k, 848, range)};
      add_person(scene, place);
      const auto frame = render_frame(scene, k, 848, 480, camera_pose(), true, 31);
      DetectionList out;
      REQUIRE(detector->detect(frame->image.view(), k, frame->pose, out) == Status::Ok);
      const Detection* d = nearest_obstacle(out, place.center_w());
      REQUIRE(d != nullptr);
      Vec3 e = d->p_w - place.center_w();
      Mat3 s = d->sigma_p_w;
      if (d->cut.image_border()) {  // height cut by the image: compare x, y only
        e.z() = 0.0;
        s(2, 2) = 1.0;
        s(0, 2) = s(2, 0) = s(1, 2) = s(2, 1) = 0.0;
      }
      const double mahalanobis = std::sqrt(e.dot(s.ldlt().solve(e)));
      INFO("range " << range << " error " << e.transpose() << " mahalanobis " << mahalanobis);
      CHECK(mahalanobis < 3.4);  // chi-square, 3 dof, 99 %
      ++checked;
    }
  CHECK(checked == 9);
}

TEST_CASE("a box cut at the top or bottom: its position covariance covers its height") {
  DetectorParams p;
  const Mat3 none = cut_box_covariance_b(false, p);
  const Mat3 cut = cut_box_covariance_b(true, p);
  CHECK(none.isZero());
  CHECK(cut(2, 2) == p.cut_position_sigma_m * p.cut_position_sigma_m);
  CHECK(cut(0, 0) == 0.0);  // the depth is measured, cut or not
  CHECK(cut(1, 1) == 0.0);

  // A person close to the camera shows neither head nor feet: the centre of its visible rows is
  // not its centre, and the reported covariance must say so (all three axes checked).
  const CameraIntrinsics k = d435_848x480();
  auto detector = std::make_unique<UDepthDetector>();
  // The detection of a person straight ahead at `range` and its error.
  auto detect_person = [&](double range, unsigned seed, Detection& d, Vec3& error) {
    sim::Scene scene;
    add_far_room(scene);
    const Placement place{range, 0.0};
    add_person(scene, place);
    const auto frame = render_frame(scene, k, 848, 480, camera_pose(), true, seed);
    DetectionList out;
    REQUIRE(detector->detect(frame->image.view(), k, frame->pose, out) == Status::Ok);
    const Detection* found = nearest_obstacle(out, place.center_w());
    REQUIRE(found != nullptr);
    d = *found;
    error = d.p_w - place.center_w();
  };
  Detection d;
  Vec3 e;
  for (double range : {1.0, 1.3}) {
    detect_person(range, 32, d, e);
    REQUIRE(d.cut.image_border());
    const double mahalanobis = std::sqrt(e.dot(d.sigma_p_w.ldlt().solve(e)));
    INFO("range " << range << " error " << e.transpose() << " mahalanobis " << mahalanobis);
    CHECK(std::abs(e.z()) > 0.05);  // the cut biases the height: the case this covers
    CHECK(mahalanobis < 3.4);
    CHECK(std::sqrt(d.sigma_p_w(2, 2)) >= p.cut_position_sigma_m);
    CHECK(std::sqrt(d.sigma_p_w(1, 1)) < 0.1);  // not cut at the sides
  }
  // Fully in view: no inflation.
  detect_person(3.0, 33, d, e);
  CHECK_FALSE(d.cut.image_border());
  CHECK(std::sqrt(d.sigma_p_w(2, 2)) < 0.1);
}
