// Bad input, degenerate images, no allocation, bit-identical repeats, any stride.
#include <catch2/catch.hpp>
#include <limits>
#include <vector>

#include "scenario.hpp"
#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

std::unique_ptr<Frame> person_frame(bool noisy) {
  sim::Scene scene;
  add_far_room(scene);
  add_person(scene, Placement{2.5, 0.2});
  add_person(scene, Placement{4.0, -0.4});
  return render_frame(scene, d435_848x480(), 848, 480, camera_pose(), noisy, 9);
}

void record(const DetectionList& list, ByteRecorder& rec) {
  rec.add(list.size());
  for (const Detection& d : list) {
    rec.add(d.t_s);
    rec.add(d.p_w);
    rec.add(d.size_w);
    rec.add(d.sigma_p_w);
    rec.add(d.sigma_s);
    rec.add(d.yaw_w);
    rec.add(d.p_b);
    rec.add(d.size_b);
    rec.add(d.u_left);
    rec.add(d.u_right);
    rec.add(d.v_top);
    rec.add(d.v_bottom);
    rec.add(d.d_top_m);
    rec.add(d.d_bottom_m);
    rec.add(d.pixel_count);
    rec.add(d.cut.image_border());
    rec.add(d.cut.range_limit());
    rec.add(d.structure);
  }
}

}  // namespace

TEST_CASE("bad input is rejected with InvalidInput and changes nothing") {
  const auto frame = person_frame(false);
  auto detector = std::make_unique<UDepthDetector>();
  DetectionList out;
  REQUIRE(detector->detect(frame->image.view(), frame->intrinsics, frame->pose, out) == Status::Ok);
  const int detections = out.size();
  REQUIRE(detections == 2);
  const int poi_cells = detector->info().poi_cells;
  const int first_count = detector->u_map().count(150, 20);

  DepthImageView image = frame->image.view();
  CameraIntrinsics k = frame->intrinsics;
  PoseEstimate pose = frame->pose;
  auto rejected = [&](const DepthImageView& i, const CameraIntrinsics& kk, const PoseEstimate& p) {
    return detector->detect(i, kk, p, out) == Status::InvalidInput;
  };
  SECTION("null data") {
    image.data = nullptr;
    CHECK(rejected(image, k, pose));
  }
  SECTION("size over capacity") {
    std::vector<std::uint16_t> big(900 * 500, 1000);
    DepthImageView wide{big.data(), 900, 480, 900, 0.0};
    DepthImageView tall{big.data(), 848, 500, 848, 0.0};
    CHECK(rejected(wide, k, pose));
    CHECK(rejected(tall, k, pose));
  }
  SECTION("stride below width") {
    image.stride = image.width - 1;
    CHECK(rejected(image, k, pose));
  }
  SECTION("non-positive or non-finite focal length") {
    k.fx = 0.0;
    CHECK(rejected(image, k, pose));
    k.fx = -430.0;
    CHECK(rejected(image, k, pose));
    k = frame->intrinsics;
    k.fy = std::numeric_limits<double>::quiet_NaN();
    CHECK(rejected(image, k, pose));
  }
  SECTION("NaN pose") {
    pose.p_w.x() = std::numeric_limits<double>::quiet_NaN();
    CHECK(rejected(image, k, pose));
  }
  SECTION("non-unit quaternion") {
    pose.q_wb.coeffs() *= 1.01;
    CHECK(rejected(image, k, pose));
  }
  CHECK(out.size() == detections);
  CHECK(detector->info().poi_cells == poi_cells);
  CHECK(detector->u_map().count(150, 20) == first_count);
}

TEST_CASE("invalid parameters make every detect() fail") {
  DetectorParams p;
  SECTION("far before near") { p.far_m = 0.2; }
  SECTION("too many bins") { p.bin_size_m = 0.01; }
  SECTION("non-positive T_ho") { p.obstacle_height_threshold_m = 0.0; }
  SECTION("unordered quantiles") { p.front_quantile = 0.99; }
  SECTION("column group not a power of two") { p.column_group = 3; }
  SECTION("NaN floor") { p.depth_sigma_floor_m = std::numeric_limits<double>::quiet_NaN(); }
  SECTION("negative cut-box sigma") { p.cut_position_sigma_m = -0.1; }
  auto detector = std::make_unique<UDepthDetector>(p);
  CHECK(detector->configuration_status() == Status::InvalidInput);
  const auto frame = person_frame(false);
  DetectionList out;
  CHECK(detector->detect(frame->image.view(), frame->intrinsics, frame->pose, out) ==
        Status::InvalidInput);
}

TEST_CASE("an all-zero or all-saturated image gives no detections") {
  const std::uint16_t value = GENERATE(std::uint16_t{0}, std::uint16_t{65535});
  std::vector<std::uint16_t> pixels(848 * 480, value);
  DepthImageView image{pixels.data(), 848, 480, 848, 0.0};
  auto detector = std::make_unique<UDepthDetector>();
  DetectionList out;
  CHECK(detector->detect(image, d435_848x480(), camera_pose(), out) == Status::Ok);
  CHECK(out.size() == 0);
  CHECK(detector->info().pixels_in_range == 0);
}

TEST_CASE("detect() makes no heap allocation") {
  const auto frame = person_frame(true);
  auto detector = std::make_unique<UDepthDetector>();
  DetectionList out;
  Status status = Status::InvalidInput;
  const DepthImageView view = frame->image.view();
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < 5; ++i) status = detector->detect(view, frame->intrinsics, frame->pose, out);
  });
  CHECK(status == Status::Ok);
  CHECK(out.size() == 2);
}

TEST_CASE("identical input gives bit-identical output") {
  const auto frame = person_frame(true);
  auto detector = std::make_unique<UDepthDetector>();
  REQUIRE_DETERMINISTIC([&](ByteRecorder& rec) {
    DetectionList out;
    rec.add(static_cast<int>(detector->detect(frame->image.view(), frame->intrinsics, frame->pose, out)));
    record(out, rec);
    // and a fresh detector agrees with one that has seen other frames
    auto fresh = std::make_unique<UDepthDetector>();
    DetectionList again;
    fresh->detect(frame->image.view(), frame->intrinsics, frame->pose, again);
    record(again, rec);
  });
}

TEST_CASE("a padded image (stride > width) gives the same detections") {
  const auto frame = person_frame(true);
  const int w = 848, h = 480, stride = 900;
  std::vector<std::uint16_t> padded(static_cast<size_t>(stride) * h, 1234);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) padded[static_cast<size_t>(v) * stride + u] = frame->image.depth_mm(u, v);
  DepthImageView view{padded.data(), w, h, stride, 0.0};
  auto detector = std::make_unique<UDepthDetector>();
  DetectionList a, b;
  REQUIRE(detector->detect(frame->image.view(), frame->intrinsics, frame->pose, a) == Status::Ok);
  REQUIRE(detector->detect(view, frame->intrinsics, frame->pose, b) == Status::Ok);
  REQUIRE(a.size() == b.size());
  for (int i = 0; i < a.size(); ++i) CHECK(a[i].p_w == b[i].p_w);
}
