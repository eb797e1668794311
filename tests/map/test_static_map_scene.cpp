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

TEST_CASE("static map scene: a pitched camera maps a near wall on its face, not smeared") {
  // Nose up or down 12 degrees (the Bebop's tilt limit, as when it brakes) 3 m from a wall 3 m
  // high: a column of the wall spans ~0.65 m of depth, more than one surface run, so each depth
  // bin is a point. Each must stand at its own pixels' height in B: at the detection's centre
  // height the wall's upper and lower rows would land up to ~0.3 m in front of and behind it.
  const double pitch = GENERATE(-12.0, 12.0);
  INFO("pitch " << pitch << " deg");
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  const double face_x = 3.0;
  scene.add_box(Vec3(face_x + 0.1, 0.0, 1.5), Vec3(0.2, 6.0, 3.0));
  PoseEstimate pose = rig_pose(0.0);
  pose.q_wb = quaternion_from_euler(EulerZyx{0.0, pitch * M_PI / 180.0, 0.0});
  for (int f = 0; f < 4; ++f) {
    pose.t_s = f / 30.0;
    REQUIRE(rig.frame(scene, pose) != Status::InvalidInput);
  }
  const StaticMap& map = *rig.map;
  int reported = 0;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!map.reported(c)) continue;
    ++reported;
    const StaticBox b = map.box_of(c, i);
    INFO("cell x [" << b.min_w.x() << ", " << b.max_w.x() << "] at y " << b.min_w.y());
    // The face's points within half a depth bin (0.05 m) plus the point extent (0.05 m).
    CHECK(b.min_w.x() >= face_x - 0.1 - 1e-9);
    CHECK(b.max_w.x() <= face_x + 0.2 + 1e-9);
  }
  CHECK(reported >= 10);
}

TEST_CASE("static map scene: a wall at grazing incidence seen by a tilted camera is mapped along it") {
  // Flying along a corridor's wall (face at y = 1.5) with the camera turned 16 degrees toward
  // it and tilted 10 degrees (pitched as when the MAV accelerates, or rolled as when it turns):
  // its rows meet the wall at distances spread over ~0.5-1 m, so each column's pixels fill
  // several depth bins and few reach T_POI. Mapped only from its POI cells, the wall ended
  // ~2.5 m ahead; the runs of candidate cells carry it to the detector's range.
  const bool roll = GENERATE(false, true);
  const double tilt = GENERATE(-10.0, 10.0) * M_PI / 180.0;
  INFO((roll ? "roll " : "pitch ") << tilt * 180.0 / M_PI << " deg");
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  const double face_y = 1.5;
  scene.add_box(Vec3(4.0, face_y + 0.1, 1.5), Vec3(10.0, 0.2, 3.0));
  PoseEstimate pose = rig_pose(0.0);
  pose.q_wb = quaternion_from_euler(
      EulerZyx{roll ? tilt : 0.0, roll ? 0.0 : tilt, 16.0 * M_PI / 180.0});
  for (int f = 0; f < 4; ++f) {
    pose.t_s = f / 30.0;
    REQUIRE(rig.frame(scene, pose) != Status::InvalidInput);
  }
  const StaticMap& map = *rig.map;
  const double s = map.params().cell_size_m;
  // In view from x ~0.9 m (the FOV's edge) to ~4.7 m (the 5 m range along the optical axis).
  bool mapped[64] = {};
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!map.reported(c)) continue;
    const StaticBox b = map.box_of(c, i);
    INFO("cell x [" << b.min_w.x() << ", " << b.max_w.x() << "] y [" << b.min_w.y() << ", "
                    << b.max_w.y() << "]");
    // On the face: within half a depth bin (0.05 m) and the point extent (0.05 m) along the
    // ray, never farther into the corridor in front of it.
    CHECK(b.min_w.y() >= face_y - 0.1);
    CHECK(b.max_w.y() <= face_y + 0.2 + 1e-9);
    const int k = static_cast<int>(std::floor(0.5 * (b.min_w.x() + b.max_w.x()) / s));
    if (k >= 0 && k < 64) mapped[k] = true;
  }
  // Along x from 1.5 to 4.5 m: every cell's stretch of the wall.
  int covered = 0, stretch = 0;
  for (int k = 15; k < 45; ++k, ++stretch) covered += mapped[k];
  INFO("covered " << covered << " of " << stretch << " cells from 1.5 to 4.5 m");
  CHECK(covered >= stretch - 2);
}

namespace {
// A wall 4 m ahead (face at 4.0 m) with a door 1.2 m wide (y -0.6 to 0.6) and 2.1 m high under
// a lintel up to 3 m, and a far wall seen through the door at 7 m (beyond the detector's 5 m
// range: still free space).
sim::Scene door_scene() {
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  scene.add_box(Vec3(4.1, -2.6, 1.5), Vec3(0.2, 4.0, 3.0));   // right of the door: y < -0.6
  scene.add_box(Vec3(4.1, 2.6, 1.5), Vec3(0.2, 4.0, 3.0));    // left of it: y > 0.6
  scene.add_box(Vec3(4.1, 0.0, 2.55), Vec3(0.2, 1.2, 0.9));   // the lintel, 2.1 to 3 m
  scene.add_box(Vec3(7.1, 0.0, 1.5), Vec3(0.2, 8.0, 3.0));
  return scene;
}

// The cell at the door's line (4.05, 0.05) put in by a static track's footprint over
// [z_lo, z_hi], from an empty frame.
void map_door_cell(MapRig* rig, double z_lo, double z_hi) {
  sim::Scene empty;
  TrackList tracks;
  tracks.push_back(
      static_track(1, Vec3(4.05, 0.05, 0.5 * (z_lo + z_hi)), Vec3(0.05, 0.05, z_hi - z_lo)));
  REQUIRE(rig->frame(empty, rig_pose(0.0), tracks) == Status::Ok);
}
}  // namespace

TEST_CASE("static map scene: a door under a lintel is cleared below the lintel only") {
  // Cells at the door's line put in by a static track from the floor to 3 m, then frames of a
  // wall 4 m ahead with a door 1.2 m wide and 2.1 m high: the cell in the door keeps only the
  // slabs at the lintel's heights, the jamb's cell stays whole.
  MapRig rig;
  map_door_cell(&rig, 0.0, 3.0);
  const StaticCell* door = rig.cell_at(4.05, 0.05);
  REQUIRE(door != nullptr);
  const std::uint16_t all_slabs = door->slabs;
  const sim::Scene scene = door_scene();
  REQUIRE(rig.frame(scene, rig_pose(0.1)) != Status::InvalidInput);
  door = rig.cell_at(4.05, 0.05);
  REQUIRE(door != nullptr);
  const std::uint16_t lintel = rig.map->slab_mask(2.2, 3.0);
  const std::uint16_t below = rig.map->slab_mask(0.0, 2.0);
  INFO("slabs before " << all_slabs << ", after " << door->slabs);
  CHECK((door->slabs & below & rig.map->slab_mask(0.6, 1.8)) == 0);  // the flight heights: free
  CHECK((door->slabs & lintel) != 0);                               // the lintel's: kept
  CHECK(rig.map->info().num_cleared == 0);
}

TEST_CASE("static map scene: a wall seen from close by goes on above and below the view") {
  // 1 m from a wall 3 m high the camera at 1.2 m sees it from ~0.65 to ~1.75 m only: the wall
  // leaves the image at its top and bottom rows, so its cells take every slab up to the last
  // and down to the first (a wall that looked 1.1 m high could be climbed over).
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  scene.add_box(Vec3(1.1, 0.0, 1.5), Vec3(0.2, 6.0, 3.0));
  for (int f = 0; f < 3; ++f) REQUIRE(rig.frame(scene, rig_pose(f / 30.0)) != Status::InvalidInput);
  const StaticMap& map = *rig.map;
  const std::uint16_t all = map.slab_mask(0.0, kStaticMapSlabs * map.params().slab_height_m);
  int reported = 0;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!map.reported(c)) continue;
    ++reported;
    INFO("cell " << c.ix << ", " << c.iy << " slabs " << c.slabs);
    CHECK(c.slabs == all);
    CHECK(c.z_min_m == Approx(0.0).margin(1e-12));
    CHECK(c.z_max_m == Approx(kStaticMapSlabs * map.params().slab_height_m).epsilon(1e-12));
  }
  CHECK(reported >= 10);
}

TEST_CASE("static map scene: a lintel above the view is kept when the door below it is seen through") {
  // Lintel cells (2.0 to 3.2 m, as a static track's footprint maps them) at the door's line,
  // then the camera 1.4 m in front of it at 1.3 m: the image's top row reaches ~2.08 m there,
  // so only the door's rows under the lintel are in view, and they see the far wall. The slabs
  // those rows judge go; the lintel's, above the image, stay (a whole-cell clearing would open
  // the door to the ceiling for the plan).
  MapRig rig;
  map_door_cell(&rig, 2.0, 3.2);
  const std::uint16_t lintel = rig.map->slab_mask(2.2, 3.2);
  REQUIRE(rig.cell_at(4.05, 0.05) != nullptr);
  REQUIRE((rig.cell_at(4.05, 0.05)->slabs & lintel) == lintel);
  const sim::Scene scene = door_scene();
  REQUIRE(rig.frame(scene, rig_pose(0.1, Vec3(2.65, 0.0, 1.3))) != Status::InvalidInput);
  const StaticCell* door = rig.cell_at(4.05, 0.05);
  REQUIRE(door != nullptr);
  INFO("slabs after " << door->slabs);
  CHECK((door->slabs & lintel) == lintel);
  CHECK(rig.map->info().num_cleared == 0);
}

TEST_CASE("static map scene: a jamb's cell ends where its pixels end, grown along the ray only") {
  // A wall face on at 4 m with a door from y = -0.6 to 0.6, seen straight on through 10
  // noiseless frames: the jamb's edge cells end at the door's edge to a pixel (2 px of the
  // U-map's column at 4 m: 0.019 m), not a point extent (0.05 m) into the door; toward the
  // camera, along the rays, they hold the face within their point extent.
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  const double face_x = 4.0, edge_y = 0.6;
  scene.add_box(Vec3(face_x + 0.1, -3.6, 1.5), Vec3(0.2, 6.0, 3.0));  // y < -0.6
  scene.add_box(Vec3(face_x + 0.1, 3.6, 1.5), Vec3(0.2, 6.0, 3.0));   // y > 0.6
  for (int f = 0; f < 10; ++f)
    REQUIRE(rig.frame(scene, rig_pose(f / 60.0)) != Status::InvalidInput);
  const StaticMap& map = *rig.map;
  const double pad = map.params().point_extent_m;
  int edge_cells = 0;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!map.reported(c)) continue;
    const StaticBox b = map.box_of(c, i);
    INFO("cell y [" << b.min_w.y() << ", " << b.max_w.y() << "] x [" << b.min_w.x() << ", "
                    << b.max_w.x() << "]");
    CHECK((b.max_w.y() <= -edge_y + 0.02 || b.min_w.y() >= edge_y - 0.02));
    if (std::fabs(std::fabs(b.min_w.y() + b.max_w.y()) / 2.0 - edge_y) < 0.1 &&
        b.min_w.x() < face_x) {
      ++edge_cells;
      // The face's pixels fall in one depth bin (0.1 m): its centre +- half a bin holds it.
      CHECK(b.min_w.x() <= face_x + 1e-9);
      CHECK(b.min_w.x() >= face_x - 2.0 * pad - 1e-9);
    }
  }
  CHECK(edge_cells >= 2);
}

TEST_CASE("static map scene: a piece of a mapped wall lies on its cells, a person in front does not") {
  // A partition 6 m wide and 2.2 m high, face on at 3 m, is mapped as structure. Turned 80
  // degrees left, the camera sees only its left end (~0.8 m wide, under the structure size):
  // the detector calls it an obstacle, the map knows it. A person 0.6 m in front of the
  // partition is not on it.
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  scene.add_box(Vec3(3.1, 0.0, 1.1), Vec3(0.2, 6.0, 2.2));
  for (int f = 0; f < 4; ++f) REQUIRE(rig.frame(scene, rig_pose(f / 60.0)) != Status::InvalidInput);
  REQUIRE(rig.map->info().num_reported >= 20);
  const PoseEstimate turned = rig_pose(0.1, Vec3(0.0, 0.0, 1.2), 80.0 * M_PI / 180.0);
  rig.render(scene, turned, false, 1);
  rig.detector->detect(rig.image.view(turned.t_s), rig_intrinsics(), turned, rig.detections);
  int pieces = 0;
  for (Detection& d : rig.detections) {
    if (d.structure) continue;
    ++pieces;
    CHECK(rig.map->mapped_structure_fraction(d, rig_intrinsics(), rig.detector->u_map(),
                                             rig.detector->depth_bins(), turned) >= 0.9);
    d.on_mapped_structure = true;  // as the pipeline marks it
  }
  REQUIRE(pieces == 1);
  // Marked so, the piece refreshes the cells it lies on and makes none.
  const int cells_before = rig.map->info().num_cells;
  REQUIRE(rig.map->update(rig.image.view(turned.t_s), rig_intrinsics(), rig.detector->u_map(),
                          rig.detector->depth_bins(), rig.detections, {}, turned) == Status::Ok);
  CHECK(rig.map->info().num_structure_points > 0);
  CHECK(rig.map->info().num_new == 0);
  CHECK(rig.map->info().num_cells == cells_before);
  sim::Scene with_person = scene;
  with_person.add_box(Vec3(2.25, 0.0, 0.9), Vec3(0.3, 0.5, 1.8));  // face at 2.1 m
  const PoseEstimate ahead = rig_pose(0.2);
  rig.render(with_person, ahead, false, 1);
  rig.detector->detect(rig.image.view(ahead.t_s), rig_intrinsics(), ahead, rig.detections);
  int people = 0;
  for (Detection& d : rig.detections) {
    if (d.structure) continue;
    ++people;
    CHECK(rig.map->mapped_structure_fraction(d, rig_intrinsics(), rig.detector->u_map(),
                                             rig.detector->depth_bins(), ahead) == 0.0);
    d.on_mapped_structure = true;  // wrongly: still no cell where nothing was mapped
  }
  REQUIRE(people == 1);
  for (Detection& d : rig.detections) d.structure = false;  // the partition too: only refreshes
  REQUIRE(rig.map->update(rig.image.view(ahead.t_s), rig_intrinsics(), rig.detector->u_map(),
                          rig.detector->depth_bins(), rig.detections, {}, ahead) == Status::Ok);
  CHECK(rig.map->info().num_new == 0);
  CHECK(rig.cell_at(2.15, 0.0) == nullptr);
  CHECK(rig.cell_at(2.05, 0.0) == nullptr);
}
