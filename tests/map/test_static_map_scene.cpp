// The static map on rendered scenes: a wall seen obliquely is mapped on its footprint and the
// free space in front of it stays empty.
#include <catch2/catch.hpp>

#include <cmath>

#include "map/map_rig.hpp"

using namespace dodge;
using namespace dodge::test;

TEST_CASE("static map scene: an oblique wall is mapped on its footprint, nothing in front") {
  const bool noisy = GENERATE(false, true);
  INFO("noisy " << noisy);
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());  // the floor
  // A wall along x at y = -1.2 (its face toward the MAV at y = -1.1), 8 m long, 3 m high.
  const double face_y = -1.1;
  scene.add_box(Vec3(4.0, face_y - 0.1, 1.5), Vec3(8.0, 0.2, 3.0));
  // The MAV flies along x at y = 0, the camera turned 20 degrees toward the wall.
  const double yaw = -20.0 * M_PI / 180.0;
  int structures = 0;
  for (int f = 0; f < 20; ++f) {
    const PoseEstimate pose = rig_pose(f / 60.0, Vec3(0.02 * f, 0.0, 1.2), yaw);
    REQUIRE(rig.frame(scene, pose, {}, noisy, 40 + f) != Status::InvalidInput);
    for (const Detection& d : rig.detections) structures += d.structure ? 1 : 0;
  }
  CHECK(structures >= 10);
  const StaticMap& map = *rig.map;
  const double s = map.params().cell_size_m;
  // Within a cell (its half diagonal and the quantisation of its key) and the depth noise (3
  // sigma at 5 m with the D435 model, ~0.27 m along the line of sight, up to 0.1 m across y
  // at 20 degrees) of the face, or inside the wall.
  const double tol_m = s + 0.15;
  int reported = 0;
  double x_min = 1e9, x_max = -1e9;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!map.reported(c)) continue;
    ++reported;
    const double x = (c.ix + 0.5) * s, y = (c.iy + 0.5) * s;
    INFO("cell centre " << x << ", " << y);
    CHECK(y <= face_y + tol_m);  // never in the free space in front of the face
    CHECK(y >= face_y - 0.2 - tol_m);
    CHECK(c.z_max_m > 1.0);
    x_min = std::fmin(x_min, x);
    x_max = std::fmax(x_max, x);
  }
  INFO("reported cells " << reported << " from x " << x_min << " to " << x_max);
  // The camera sees the face from ~3 m (the FOV's edge) to its 5 m range along the wall.
  CHECK(reported >= 10);
  CHECK(x_max - x_min >= 1.5);
}

TEST_CASE("static map scene: a wall that is taken away is cleared as the camera sees through") {
  MapRig rig;
  sim::Scene wall;
  wall.add_plane(Vec3::Zero(), Vec3::UnitZ());
  wall.add_box(Vec3(3.1, 0.0, 1.5), Vec3(0.2, 6.0, 3.0));  // face on at 3 m
  for (int f = 0; f < 3; ++f) REQUIRE(rig.frame(wall, rig_pose(f / 60.0)) != Status::InvalidInput);
  REQUIRE(rig.map->info().num_reported >= 10);
  // The wall is gone; a farther one at 4.5 m shows the space behind.
  sim::Scene far;
  far.add_plane(Vec3::Zero(), Vec3::UnitZ());
  far.add_box(Vec3(4.6, 0.0, 1.5), Vec3(0.2, 12.0, 3.0));
  REQUIRE(rig.frame(far, rig_pose(0.1)) != Status::InvalidInput);
  const StaticMap& map = *rig.map;
  const double s = map.params().cell_size_m;
  // Cells in view in front of the far wall are gone; the wall's ends beyond the FOV's edge
  // (424 / 430 px: 44.6 degrees) are out of view and kept.
  int near_in_view = 0, near_out_of_view = 0;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    const double x = (c.ix + 0.5) * s, y = (c.iy + 0.5) * s;
    if (!c.occupied || x >= 3.5) continue;
    INFO("cell centre " << x << ", " << y);
    const bool in_view = std::fabs(y) < 0.95 * x * 424.0 / 430.0;
    ++(in_view ? near_in_view : near_out_of_view);
    CHECK(std::fabs(y) > 2.7);
  }
  CHECK(near_in_view == 0);
  CHECK(near_out_of_view <= 4);
  CHECK(map.info().num_cleared >= 10);
}
