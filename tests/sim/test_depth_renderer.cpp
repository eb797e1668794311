// The synthetic depth camera: exact depth of each primitive, frames and pixel conventions,
// occlusion, labels, bad input, and no allocation once the image is sized.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "sim/depth_renderer.hpp"
#include "support/allocation_counter.hpp"

using namespace dodge;
using namespace dodge::sim;

namespace {

CameraIntrinsics d435_848() { return CameraIntrinsics{430.0, 430.0, 424.0, 240.0}; }

PoseEstimate camera_at(const Vec3& p, double roll = 0.0, double pitch = 0.0, double yaw = 0.0) {
  PoseEstimate pose;
  pose.p_w = p;
  pose.q_wb = quaternion_from_euler(EulerZyx{roll, pitch, yaw});
  return pose;
}

DepthImage render_exact(const Scene& scene, const PoseEstimate& pose) {
  DepthImage image(848, 480);
  std::mt19937_64 rng(1);
  REQUIRE(render(scene, d435_848(), pose, DepthNoise{}, rng, image) == Status::Ok);
  return image;
}

}  // namespace

TEST_CASE("renderer: depth is the distance along the optical axis, in mm") {
  const auto k = d435_848();
  SECTION("a floor 1.2 m below a level camera") {
    Scene scene;
    scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
    const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2)));
    for (int v : {250, 300, 400, 479}) {
      const double expected = 1.2 * k.fy / (v - k.cy);
      for (int u : {0, 424, 847}) {
        INFO("u " << u << " v " << v);
        CHECK(std::abs(image.depth_mm(u, v) - expected * 1000.0) <= 0.5);
        CHECK(image.label(u, v) == 0);
      }
    }
    // The horizon and above: nothing.
    CHECK(image.depth_mm(424, 100) == 0);
    CHECK(image.label(424, 100) == -1);
    CHECK(image.depth_mm(424, 240) == 0);
  }
  SECTION("a wall across the view is flat in depth") {
    Scene scene;
    scene.add_plane(Vec3(4.0, 0, 0), Vec3::UnitX());
    const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2)));
    for (int v : {0, 240, 479})
      for (int u : {0, 424, 847}) CHECK(image.depth_mm(u, v) == 4000);
  }
  SECTION("an ellipsoid's front point and silhouette") {
    Scene scene;
    scene.add_ellipsoid(Vec3(3.0, 0, 1.2), Vec3(0.4, 0.3, 0.9));
    const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2)));
    CHECK(image.depth_mm(424, 240) == 2600);
    // y = +0.3 (left) at depth ~3: u = cx - f*0.3/3 = 381; just outside it nothing.
    CHECK(image.depth_mm(378, 240) == 0);
    CHECK(image.depth_mm(386, 240) > 0);
    CHECK(image.depth_mm(424, 240 - 127) > 0);   // the top tangent (z 0.89 at 2.95 m) is 130 px up
    CHECK(image.depth_mm(424, 240 - 133) == 0);
  }
  SECTION("a box, yawed by 45 degrees, shows its vertical edge first") {
    Scene scene;
    scene.add_box(Vec3(3.0, 0, 1.2), Vec3(1.0, 1.0, 1.0), kPi / 4.0);
    const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2)));
    CHECK(std::abs(image.depth_mm(424, 240) - (3.0 - std::sqrt(0.5)) * 1000.0) <= 1.0);
    Scene straight;
    straight.add_box(Vec3(3.0, 0, 1.2), Vec3(1.0, 1.0, 1.0));
    CHECK(render_exact(straight, camera_at(Vec3(0, 0, 1.2))).depth_mm(424, 240) == 2500);
  }
  SECTION("a vertical cylinder: side ahead, cap from above") {
    Scene scene;
    scene.add_cylinder(3.0, 0.0, 0.0, 0.25, 1.0);
    CHECK(render_exact(scene, camera_at(Vec3(0, 0, 0.5))).depth_mm(424, 240) == 2750);
    // Looking straight down from 2 m above the cylinder's axis: its top at z = 1 is 1 m away.
    const auto down = render_exact(scene, camera_at(Vec3(3.0, 0, 2.0), 0.0, kPi / 2.0, 0.0));
    CHECK(down.depth_mm(424, 240) == 1000);
  }
}

TEST_CASE("renderer: camera pose follows PoseEstimate's p_w, q_wb convention") {
  Scene scene;
  scene.add_ellipsoid(Vec3(0.0, 3.0, 1.2), Vec3(0.3, 0.3, 0.3));  // to the left of the origin
  SECTION("yaw +90 degrees (counter-clockwise) faces +y") {
    const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2), 0, 0, kPi / 2.0));
    CHECK(image.depth_mm(424, 240) == 2700);
  }
  SECTION("unrotated, the object is in the left part of the image only at its bearing") {
    const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2)));
    CHECK(image.depth_mm(424, 240) == 0);
  }
  SECTION("pitch > 0 is nose down: the floor is at the image centre") {
    Scene floor;
    floor.add_plane(Vec3::Zero(), Vec3::UnitZ());
    const double pitch = deg_to_rad(30.0);
    const auto image = render_exact(floor, camera_at(Vec3(0, 0, 1.5), 0, pitch, 0));
    CHECK(std::abs(image.depth_mm(424, 240) - 1500.0 / std::sin(pitch)) <= 1.0);
  }
  SECTION("roll > 0 is right side down: the floor rises on the image's right") {
    Scene floor;
    floor.add_plane(Vec3::Zero(), Vec3::UnitZ());
    const auto image = render_exact(floor, camera_at(Vec3(0, 0, 1.2), deg_to_rad(10.0), 0, 0));
    // Row where the floor starts is higher up (smaller v) on the right.
    auto first_floor_row = [&](int u) {
      for (int v = 0; v < 480; ++v)
        if (image.depth_mm(u, v) > 0) return v;
      return 480;
    };
    CHECK(first_floor_row(800) < first_floor_row(50));
  }
}

TEST_CASE("renderer: the nearest surface wins and labels name it") {
  Scene scene;
  scene.add_plane(Vec3(6.0, 0, 0), Vec3::UnitX());
  const int near_id = scene.add_person(2.0, 0.0);
  const int far_id = scene.add_person(4.0, 0.6);
  const auto image = render_exact(scene, camera_at(Vec3(0, 0, 1.2)));
  CHECK(image.label(424, 240) == near_id);
  CHECK(std::abs(image.exact_depth_m(424, 240) - image.depth_mm(424, 240) / 1000.0) <= 0.0005);
  // At camera height the near person covers u 343..505, the far one 319..400: it shows beside.
  CHECK(image.label(330, 240) == far_id);
  CHECK(image.label(380, 240) == near_id);
  CHECK(image.depth_mm(330, 240) > 3600);
  CHECK(image.label(0, 240) == 0);  // the wall
}

TEST_CASE("renderer: bad input leaves the image unchanged") {
  Scene scene;
  scene.add_person(2.0, 0.0);
  DepthImage image(64, 48);
  image.depth_mm(5, 5) = 1234;
  std::mt19937_64 rng(3);
  CameraIntrinsics bad_k{0.0, 430.0, 32.0, 24.0};
  CHECK(render(scene, bad_k, camera_at(Vec3(0, 0, 1.2)), DepthNoise{}, rng, image) ==
        Status::InvalidInput);
  PoseEstimate bad_pose = camera_at(Vec3(0, 0, 1.2));
  bad_pose.q_wb.coeffs() *= 2.0;
  CHECK(render(scene, CameraIntrinsics{50, 50, 32, 24}, bad_pose, DepthNoise{}, rng, image) ==
        Status::InvalidInput);
  DepthNoise bad_noise;
  bad_noise.dropout_prob = 2.0;
  CHECK(render(scene, CameraIntrinsics{50, 50, 32, 24}, camera_at(Vec3(0, 0, 1.2)), bad_noise,
               rng, image) == Status::InvalidInput);
  DepthImage empty;
  CHECK(render(scene, CameraIntrinsics{50, 50, 32, 24}, camera_at(Vec3(0, 0, 1.2)), DepthNoise{},
               rng, empty) == Status::InvalidInput);
  CHECK(image.depth_mm(5, 5) == 1234);
}

TEST_CASE("renderer: no heap allocation once the image is sized") {
  Scene scene;
  scene.add_room(-1, 8, -4, 4, 3);
  scene.add_person(3.0, 0.5);
  DepthImage image(848, 480);
  std::mt19937_64 rng(5);
  DepthNoise noise;
  noise.enabled = true;
  Status status = Status::InvalidInput;
  REQUIRE_NO_ALLOCATIONS({
    status = render(scene, d435_848(), camera_at(Vec3(0, 0, 1.2)), noise, rng, image);
  });
  CHECK(status == Status::Ok);
}

TEST_CASE("renderer: the AVX2 and the portable kernels render the same frame, bit for bit") {
  if (!simd_kernel_available(SimdKernel::Avx2)) {
    WARN("no AVX2 on this CPU: only the portable kernel runs here");
    return;
  }
  Scene scene;
  scene.add_room(-1, 8, -4, 4, 3);
  scene.add_person(3.0, 0.5);
  scene.add_person(1.5, -0.6);
  scene.add_box(Vec3(4.0, -1.5, 0.5), Vec3(0.6, 0.8, 1.0), 0.4);
  scene.add_cylinder(5.0, 1.5, 0.0, 0.3, 2.0);
  scene.add_plane(Vec3(6.0, 0.0, 0.0), Vec3(-1.0, 0.3, 0.1).normalized());  // a slanted wall
  // Tilted and turned: the nearest plane changes along the rows (the span splits).
  const auto pose = GENERATE(camera_at(Vec3(0, 0, 1.2)), camera_at(Vec3(0.5, 0.3, 1.0), 0.1, 0.15, 0.4),
                             camera_at(Vec3(1.0, -1.0, 2.0), -0.2, 0.5, -0.7));
  auto noisy = GENERATE(false, true);
  DepthNoise noise;
  noise.enabled = noisy;
  DepthImage a(848, 480), b(848, 480);
  std::mt19937_64 ra(5), rb(5);
  RenderInfo ia, ib;
  REQUIRE(render(scene, d435_848(), pose, noise, ra, a, ia, SimdKernel::Avx2) == Status::Ok);
  REQUIRE(render(scene, d435_848(), pose, noise, rb, b, ib, SimdKernel::Portable) == Status::Ok);
  long differ_mm = 0, differ_exact = 0, differ_label = 0, planes = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      differ_mm += a.depth_mm(u, v) != b.depth_mm(u, v);
      // Bit for bit: +inf equals +inf, and no NaN is written.
      differ_exact += a.exact_depth_m(u, v) != b.exact_depth_m(u, v);
      differ_label += a.label(u, v) != b.label(u, v);
      planes += a.label(u, v) >= 0 && a.label(u, v) < 6;
    }
  CHECK(differ_mm == 0);
  CHECK(differ_exact == 0);
  CHECK(differ_label == 0);
  CHECK(planes > 848 * 480 / 4);
  CHECK(ia.pixels_hit == ib.pixels_hit);
  CHECK(ia.pixels_dropped == ib.pixels_dropped);
}

TEST_CASE("renderer: objects wholly behind the camera are culled and change no pixel") {
  Scene room, with_behind;
  room.add_room(-3, 8, -4, 4, 3);
  with_behind.add_room(-3, 8, -4, 4, 3);
  with_behind.add_person(-1.0, 0.3);                                  // passed by
  with_behind.add_box(Vec3(-0.4, -0.5, 1.2), Vec3(0.2, 0.3, 0.4), 0.7);  // just behind
  with_behind.add_person(0.2, 0.0);  // straddling the camera plane: still drawn (beside the lens)
  room.add_person(0.2, 0.0);
  const PoseEstimate pose = camera_at(Vec3(0, 0, 1.2));
  const DepthImage a = render_exact(room, pose), b = render_exact(with_behind, pose);
  long differ = 0, shows_straddler = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      differ += a.depth_mm(u, v) != b.depth_mm(u, v) || a.exact_depth_m(u, v) != b.exact_depth_m(u, v);
      shows_straddler += b.label(u, v) == 8;
    }
  CHECK(differ == 0);
  CHECK(shows_straddler > 1000);
}
