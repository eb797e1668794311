// The rasterising renderer against the definition: one ray per pixel, cast at every primitive
// (ray_intersect.hpp's intersect()), the nearest hit winning (the lower id on equal depth),
// rounded to mm with std::lround. Random rooms, boxes, ellipsoids and cylinders, seen from
// random poses, in any insertion order, including objects reaching behind the camera.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "dodge/math/rotation.hpp"
#include "sim/depth_renderer.hpp"
#include "sim/ray_intersect.hpp"

using namespace dodge;
using namespace dodge::sim;

namespace {

struct Reference {
  std::vector<double> depth;
  std::vector<int> label;
};

Reference cast_every_ray(const Scene& scene, const CameraIntrinsics& k, const PoseEstimate& pose,
                         int w, int h) {
  Reference ref;
  ref.depth.assign(static_cast<std::size_t>(w) * h, kNoHit);
  ref.label.assign(static_cast<std::size_t>(w) * h, -1);
  const Mat3 r = pose.q_wb.normalized().toRotationMatrix();
  std::vector<PreparedPrimitive> prepared;
  for (int id = 0; id < scene.size(); ++id) prepared.push_back(prepare(scene.primitive(id), pose.p_w));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Vec3 dir = r * Vec3(1.0, -(u - k.cx) / k.fx, -(v - k.cy) / k.fy);
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      for (int id = 0; id < scene.size(); ++id) {
        const double t = intersect(prepared[static_cast<std::size_t>(id)], dir, 1e-6);
        if (t < ref.depth[i]) {
          ref.depth[i] = t;
          ref.label[i] = id;
        }
      }
    }
  return ref;
}

std::uint16_t lround_mm(double z) {
  if (!(z > 0.0) || z > 65.535) return 0;
  return static_cast<std::uint16_t>(std::clamp(std::lround(z * 1000.0), 1L, 65535L));
}

Scene random_scene(std::mt19937_64& rng, bool objects_first) {
  std::uniform_real_distribution<double> x(0.5, 7.0), y(-3.0, 3.0), z(0.2, 2.5), s(0.1, 1.2),
      yaw(-3.2, 3.2);
  Scene scene;
  auto add_objects = [&] {
    for (int i = 0; i < 3; ++i) scene.add_box(Vec3(x(rng), y(rng), z(rng)), Vec3(s(rng), s(rng), s(rng)), yaw(rng));
    for (int i = 0; i < 3; ++i)
      scene.add_ellipsoid(Vec3(x(rng), y(rng), z(rng)), Vec3(s(rng), s(rng), s(rng)), yaw(rng));
    for (int i = 0; i < 2; ++i) scene.add_cylinder(x(rng), y(rng), 0.0, 0.5 * s(rng), 2.0 * s(rng));
    // One object around the camera's neighbourhood: corners behind the image plane.
    scene.add_ellipsoid(Vec3(0.3, 0.2, 1.3), Vec3(0.5, 0.3, 0.4), yaw(rng));
  };
  if (objects_first) add_objects();
  scene.add_room(-1.5, 8.0, -3.5, 3.5, 3.0);
  scene.add_plane(Vec3(5.0, 0.0, 0.0), Vec3(1.0, 0.3, 0.0));  // a slanted wall inside the room
  if (!objects_first) add_objects();
  return scene;
}

}  // namespace

TEST_CASE("renderer: every pixel as casting its ray at every primitive gives", "[property]") {
  const int w = 424, h = 240;
  const CameraIntrinsics k{215.0, 215.0, 211.7, 120.3};
  std::mt19937_64 rng(20261214);
  std::uniform_real_distribution<double> angle(-0.35, 0.35), yaw(-3.2, 3.2);
  for (int trial = 0; trial < 12; ++trial) {
    const Scene scene = random_scene(rng, trial % 2 == 1);
    PoseEstimate pose;
    pose.p_w = Vec3(0.0, 0.0, 1.2);
    pose.q_wb = quaternion_from_euler(EulerZyx{angle(rng), angle(rng), trial < 4 ? 0.0 : yaw(rng)});
    DepthImage image(w, h);
    std::mt19937_64 unused(1);
    RenderInfo info;
    REQUIRE(render(scene, k, pose, DepthNoise{}, unused, image, info) == Status::Ok);
    const Reference ref = cast_every_ray(scene, k, pose, w, h);
    // The renderer's depth buffer is float (the planes' per-pixel division too): against the
    // double ray cast, a relative difference of float rounding amplified by the plane's
    // grazing angle (|n . d| small against its terms), kRelTol; the millimetres then differ by
    // at most 1 and only where the double depth lies that close to a half millimetre.
    constexpr double kRelTol = 2e-6;
    int depth_mismatch = 0, label_mismatch = 0, mm_mismatch = 0, mm_far = 0, hits = 0;
    double worst = 0.0;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * w + u;
        const double a = image.exact_depth_m(u, v), b = ref.depth[i];
        hits += std::isfinite(b) ? 1 : 0;
        const double diff = std::isinf(a) && std::isinf(b) ? 0.0 : std::abs(a - b);
        const double rel = diff / std::max(1.0, b);
        worst = std::max(worst, rel);
        if (!(rel <= kRelTol)) ++depth_mismatch;
        // At equal depth (two surfaces meeting) either id may win by rounding.
        if (image.label(u, v) != ref.label[i] && !(rel <= kRelTol)) ++label_mismatch;
        const int mm_diff = std::abs(int{image.depth_mm(u, v)} - int{lround_mm(b)});
        mm_mismatch += mm_diff != 0;
        mm_far += mm_diff > 1;
      }
    INFO("trial " << trial << " worst relative depth difference " << worst << ", "
                  << mm_mismatch << " of " << hits << " hits 1 mm off");
    CHECK(depth_mismatch == 0);
    CHECK(label_mismatch == 0);
    CHECK(mm_far == 0);
    CHECK(mm_mismatch <= hits / 500);
    CHECK(info.pixels_hit == hits);
  }
}
