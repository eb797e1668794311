// The scenes: two people overlapping, a person beside a wall, empty rooms, walls as
// structure, a pitched and rolled camera.
#include <catch2/catch.hpp>

#include "scenario.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

struct Result {
  Status status = Status::InvalidInput;
  DetectionList list;
};

Result detect(const sim::Scene& scene, const PoseEstimate& pose, bool noisy, unsigned long seed = 7) {
  const auto frame = render_frame(scene, d435_848x480(), 848, 480, pose, noisy, seed);
  auto detector = std::make_unique<UDepthDetector>();
  Result r;
  r.status = detector->detect(frame->image.view(), frame->intrinsics, frame->pose, r.list);
  return r;
}

void check_person(const Result& r, const Placement& place, double tol_scale = 1.0) {
  const Detection* d = nearest_obstacle(r.list, place.center_w());
  REQUIRE(d != nullptr);
  const double err = (d->p_w - place.center_w()).head<2>().norm();
  INFO("person at range " << place.range_m << ": horizontal error " << err << ", size "
                          << d->size_w.transpose());
  CHECK(err <= tol_scale * centre_tolerance(place.range_m));
  CHECK(std::abs(d->size_w.y() - 2 * kPersonRadius) <= 0.2 * 2 * kPersonRadius);
}

}  // namespace

TEST_CASE("two people overlapping in the image at different ranges are two detections") {
  const bool noisy = GENERATE(false, true);
  sim::Scene scene;
  add_far_room(scene);
  const Placement near{2.0, 0.0}, far{3.5, deg_to_rad(9.0)};  // far one half hidden
  add_person(scene, near);
  add_person(scene, far);
  const Result r = detect(scene, camera_pose(), noisy);
  INFO("noisy " << noisy);
  REQUIRE(r.status == Status::Ok);
  CHECK(count_obstacles(r.list) == 2);
  check_person(r, near);
  // The far person shows only its left half: its centre is found within a person's radius.
  const Detection* d = nearest_obstacle(r.list, far.center_w());
  REQUIRE(d != nullptr);
  CHECK(d != nearest_obstacle(r.list, near.center_w()));
  CHECK((d->p_w - far.center_w()).head<2>().norm() <= kPersonRadius);
}

TEST_CASE("a person next to a wall is separate from the wall") {
  const bool noisy = GENERATE(false, true);
  INFO("noisy " << noisy);
  SECTION("a side wall 0.25 m beside the person") {
    sim::Scene scene;
    add_far_room(scene);
    scene.add_plane(Vec3(0.0, -1.5, 0.0), Vec3::UnitY());
    const Placement place{3.0, std::atan2(-0.85, 3.0)};
    add_person(scene, Placement{std::hypot(3.0, 0.85), place.bearing_rad});
    const Result r = detect(scene, camera_pose(), noisy);
    REQUIRE(r.status == Status::Ok);
    CHECK(count_obstacles(r.list) == 1);
    check_person(r, Placement{std::hypot(3.0, 0.85), place.bearing_rad});
    int structures = 0;
    for (const Detection& d : r.list) structures += d.structure ? 1 : 0;
    CHECK(structures >= 1);
  }
  SECTION("a back wall 0.5 m behind the person") {
    sim::Scene scene;
    add_far_room(scene);
    scene.add_plane(Vec3(3.9, 0.0, 0.0), Vec3::UnitX());
    const Placement place{3.0, deg_to_rad(10.0)};
    add_person(scene, place);
    const Result r = detect(scene, camera_pose(), noisy);
    REQUIRE(r.status == Status::Ok);
    CHECK(count_obstacles(r.list) == 1);
    check_person(r, place);
  }
}

TEST_CASE("an empty room gives no obstacle") {
  const bool noisy = GENERATE(false, true);
  INFO("noisy " << noisy);
  SECTION("walls beyond the 5 m range") {
    sim::Scene scene;
    add_far_room(scene);
    const Result r = detect(scene, camera_pose(), noisy);
    REQUIRE(r.status == Status::Ok);
    CHECK(r.list.size() == 0);
  }
  SECTION("a small room: walls within range are structure") {
    sim::Scene scene;
    scene.add_room(-1.0, 4.0, -2.5, 2.5, 2.6);
    for (double yaw : {0.0, 0.6, -0.6}) {
      const Result r = detect(scene, camera_pose(0.0, 0.0, yaw), noisy);
      INFO("yaw " << yaw);
      REQUIRE(r.status == Status::Ok);
      CHECK(count_obstacles(r.list) == 0);
      CHECK(r.list.size() >= 1);
    }
  }
}

TEST_CASE("a wall is a structure detection") {
  sim::Scene scene;
  add_far_room(scene);
  scene.add_box(Vec3(3.0, 0.3, 1.5), Vec3(0.2, 3.0, 3.0));  // 3 m wide, 3 m tall panel
  const Result r = detect(scene, camera_pose(), false);
  REQUIRE(r.status == Status::Ok);
  REQUIRE(r.list.size() == 1);
  CHECK(r.list[0].structure);
  // Its front face is at 2.9 m (the U-map box starts in that bin); a flat panel is no round
  // obstacle, so its centre is only roughly behind the face.
  CHECK(r.list[0].d_top_m > 2.75);
  CHECK(r.list[0].d_top_m <= 2.9);
  CHECK(r.list[0].p_w.x() > 2.9);
  CHECK(r.list[0].p_w.x() < 3.8);
  CHECK(r.list[0].size_w.y() > 1.5);
  CHECK(r.list[0].cut.image_border());
}

TEST_CASE("a pitched or rolled camera keeps world position and height (eq. 4)") {
  const double angle = deg_to_rad(GENERATE(-10.0, 10.0));
  const bool pitch = GENERATE(true, false);
  const Placement place{4.0, deg_to_rad(GENERATE(0.0, 15.0))};
  sim::Scene scene;
  add_far_room(scene);
  add_person(scene, place);
  const PoseEstimate pose = pitch ? camera_pose(0.0, angle, 0.0) : camera_pose(angle, 0.0, 0.0);
  const Result r = detect(scene, pose, false);
  INFO((pitch ? "pitch " : "roll ") << rad_to_deg(angle) << " bearing "
                                    << rad_to_deg(place.bearing_rad));
  REQUIRE(r.status == Status::Ok);
  CHECK(count_obstacles(r.list) == 1);
  const Detection* d = nearest_obstacle(r.list, place.center_w());
  REQUIRE(d != nullptr);
  CHECK_FALSE(d->cut.image_border());
  CHECK((d->p_w - place.center_w()).norm() <= centre_tolerance(place.range_m));
  CHECK(std::abs(d->size_w.z() - kPersonHeight) <= 0.2 * kPersonHeight);
  CHECK(std::abs(d->size_w.y() - 2 * kPersonRadius) <= 0.2 * 2 * kPersonRadius);
}
