// StaticMap (core/dodge/map): merge and min_hits, forgetting, clearing by free space, slot
// aliasing at capacity, boxes_near, validation, no allocation and determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"
#include "map/map_rig.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

// A wall-like box seen face on: x from x_front to x_front + 0.2, y in [y_lo, y_hi], z in
// [z_lo, z_hi].
void add_wall(sim::Scene& scene, double x_front, double y_lo, double y_hi, double z_lo = 0.0,
              double z_hi = 3.0) {
  scene.add_box(Vec3(x_front + 0.1, 0.5 * (y_lo + y_hi), 0.5 * (z_lo + z_hi)),
                Vec3(0.2, y_hi - y_lo, z_hi - z_lo));
}

TrackList one_track(const Track& t) {
  TrackList list;
  list.push_back(t);
  return list;
}

// A small static track: one cell at (x, y).
Track post(int id, double x, double y, double z_lo = 0.0, double z_hi = 1.8) {
  return static_track(id, Vec3(x, y, 0.5 * (z_lo + z_hi)), Vec3(0.05, 0.05, z_hi - z_lo));
}

}  // namespace

TEST_CASE("static map parameters: each out-of-range value is refused") {
  CHECK(validate(StaticMapParams{}) == Status::Ok);
  auto refused = [](auto edit) {
    StaticMapParams p;
    edit(p);
    return validate(p) == Status::InvalidInput && StaticMap(p).init_status() == Status::InvalidInput;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(refused([](StaticMapParams& p) { p.cell_size_m = 0.0; }));
  CHECK(refused([](StaticMapParams& p) { p.cell_size_m = 0.01; }));
  CHECK(refused([](StaticMapParams& p) { p.cell_size_m = 2.5; }));
  CHECK(refused([&](StaticMapParams& p) { p.cell_size_m = nan; }));
  CHECK(refused([](StaticMapParams& p) { p.window_side_cells = 0; }));
  CHECK(refused([](StaticMapParams& p) { p.window_side_cells = kMaxStaticMapSide + 1; }));
  CHECK(refused([](StaticMapParams& p) { p.min_hits = 0; }));
  CHECK(refused([](StaticMapParams& p) { p.keep_time_s = 0.0; }));
  CHECK(refused([](StaticMapParams& p) { p.keep_time_s = INFINITY; }));
  CHECK(refused([](StaticMapParams& p) { p.clear_margin_m = -0.1; }));
  CHECK(refused([&](StaticMapParams& p) { p.clear_margin_m = nan; }));
  CHECK(refused([](StaticMapParams& p) { p.min_return_pixels = 0; }));
  CHECK(refused([](StaticMapParams& p) { p.query_radius_m = 0.0; }));
  CHECK(refused([](StaticMapParams& p) { p.query_radius_m = -1.0; }));
  CHECK(refused([](StaticMapParams& p) { p.track_min_static_age_s = -0.1; }));
  CHECK(refused([&](StaticMapParams& p) { p.track_min_static_age_s = nan; }));
  // A map with refused parameters refuses every update.
  StaticMapParams bad;
  bad.min_hits = 0;
  MapRig rig(bad);
  sim::Scene empty;
  CHECK(rig.frame(empty, rig_pose(0.0)) == Status::InvalidInput);
}

TEST_CASE("static map: a cell is reported after min_hits frames and merges its z range") {
  MapRig rig;
  sim::Scene empty;  // no data: nothing is cleared
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(post(1, 2.0, 0.5, 0.2, 1.0))) == Status::Ok);
  const StaticCell* cell = rig.cell_at(2.0, 0.5);
  REQUIRE(cell != nullptr);
  CHECK(cell->hits == 1);
  CHECK_FALSE(rig.map->reported(*cell));
  CHECK(rig.map->info().num_cells == 1);
  CHECK(rig.map->info().num_reported == 0);
  StaticBoxList boxes;
  CHECK(rig.map->boxes_near(Vec3(0, 0, 1), 5.0, &boxes) == Status::Ok);
  CHECK(boxes.empty());

  // The same frame time again is a duplicate: no second hit.
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(post(1, 2.0, 0.5, 0.2, 1.0))) == Status::Ok);
  CHECK(rig.map->info().repeated_timestamp);
  CHECK(rig.cell_at(2.0, 0.5)->hits == 1);

  REQUIRE(rig.frame(empty, rig_pose(0.1), one_track(post(1, 2.0, 0.5, 0.5, 1.6))) == Status::Ok);
  cell = rig.cell_at(2.0, 0.5);
  REQUIRE(cell != nullptr);
  CHECK(cell->hits == 2);
  CHECK(rig.map->reported(*cell));
  CHECK(cell->z_min_m == Approx(0.2));
  CHECK(cell->z_max_m == Approx(1.6));
  CHECK(cell->last_seen_t_s == 0.1);
  CHECK(rig.map->info().num_reported == 1);
  REQUIRE(rig.map->boxes_near(Vec3(0, 0, 1), 5.0, &boxes) == Status::Ok);
  REQUIRE(boxes.size() == 1);
  CHECK(boxes[0].min_w.x() <= 2.0);
  CHECK(boxes[0].max_w.x() > 2.0);
  CHECK(boxes[0].max_w.x() - boxes[0].min_w.x() == Approx(rig.map->params().cell_size_m));
  CHECK(boxes[0].min_w.z() == Approx(0.2));
  CHECK(boxes[0].max_w.z() == Approx(1.6));

  // A dynamic, a coasting or a tentative track adds nothing.
  Track walker = post(2, 3.0, -1.0);
  walker.motion = MotionLabel::Dynamic;
  Track coasting = post(3, 3.0, 1.0);
  coasting.status = TrackStatus::Coasting;
  Track tentative = post(4, 3.5, 0.0);
  tentative.status = TrackStatus::Tentative;
  TrackList others;
  others.push_back(walker);
  others.push_back(coasting);
  others.push_back(tentative);
  REQUIRE(rig.frame(empty, rig_pose(0.2), others) == Status::Ok);
  CHECK(rig.map->info().num_cells == 1);
}

TEST_CASE("static map: a static track's yawed footprint is rasterised by cell centre") {
  MapRig rig;
  sim::Scene empty;
  // 1.2 m x 0.3 m, long axis at 45 degrees.
  const double yaw = 0.25 * M_PI;
  const Vec3 centre(3.0, 1.0, 0.5);
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(static_track(1, centre, Vec3(1.2, 0.3, 1.0), yaw))) ==
          Status::Ok);
  const StaticMap& map = *rig.map;
  const double s = map.params().cell_size_m;
  int cells = 0;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!c.occupied) continue;
    ++cells;
    const double dx = (c.ix + 0.5) * s - centre.x(), dy = (c.iy + 0.5) * s - centre.y();
    CHECK(std::fabs(std::cos(yaw) * dx + std::sin(yaw) * dy) <= 0.6);
    CHECK(std::fabs(-std::sin(yaw) * dx + std::cos(yaw) * dy) <= 0.15);
    CHECK(c.z_min_m == Approx(0.0));
    CHECK(c.z_max_m == Approx(1.0));
  }
  // 0.36 m² of footprint: about 0.36 / s² cells, give or take the cells the edge cuts.
  const double expected = 0.36 / (s * s);
  CHECK(cells >= 0.6 * expected);
  CHECK(cells <= 1.5 * expected);
  CHECK(map.info().num_track_cells == cells);
}

TEST_CASE("static map: a static track enters only once settled, and never while coasting") {
  MapRig rig;
  sim::Scene empty;
  Track young = static_track(1, Vec3(3.0, 0.0, 0.9), Vec3(0.5, 0.5, 1.8));
  young.born_t_s = young.t_s - 0.5 * rig.map->params().track_min_static_age_s;
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(young)) == Status::Ok);
  CHECK(rig.map->info().num_track_cells == 0);
  Track coasting = static_track(2, Vec3(3.0, 0.0, 0.9), Vec3(0.5, 0.5, 1.8));
  coasting.status = TrackStatus::Coasting;
  REQUIRE(rig.frame(empty, rig_pose(0.1), one_track(coasting)) == Status::Ok);
  CHECK(rig.map->info().num_track_cells == 0);
  Track dynamic = static_track(3, Vec3(3.0, 0.0, 0.9), Vec3(0.5, 0.5, 1.8));
  dynamic.motion = MotionLabel::Dynamic;
  REQUIRE(rig.frame(empty, rig_pose(0.2), one_track(dynamic)) == Status::Ok);
  CHECK(rig.map->info().num_track_cells == 0);
  Track settled = young;
  settled.born_t_s = settled.t_s - rig.map->params().track_min_static_age_s;
  REQUIRE(rig.frame(empty, rig_pose(0.3), one_track(settled)) == Status::Ok);
  CHECK(rig.map->info().num_track_cells > 0);
}

TEST_CASE("static map: a cell not seen for keep_time_s is forgotten") {
  StaticMapParams p;
  p.keep_time_s = 2.0;
  MapRig rig(p);
  sim::Scene empty;
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(post(1, 2.0, 0.0))) == Status::Ok);
  REQUIRE(rig.frame(empty, rig_pose(0.1), one_track(post(1, 2.0, 0.0))) == Status::Ok);
  REQUIRE(rig.frame(empty, rig_pose(2.1)) == Status::Ok);  // exactly keep_time_s: kept
  CHECK(rig.cell_at(2.0, 0.0) != nullptr);
  CHECK(rig.map->info().num_forgotten == 0);
  REQUIRE(rig.frame(empty, rig_pose(2.15)) == Status::Ok);
  CHECK(rig.cell_at(2.0, 0.0) == nullptr);
  CHECK(rig.map->info().num_forgotten == 1);
  CHECK(rig.map->info().num_cells == 0);
}

TEST_CASE("static map: free space clears the cells it saw through, nothing else") {
  MapRig rig;
  sim::Scene empty;
  // Cells put in by static tracks, then frames of walls.
  TrackList tracks;
  tracks.push_back(post(1, 2.0, 0.0));        // in front of the wall at 4 m: cleared
  tracks.push_back(post(2, 4.6, 0.3));        // behind it: kept
  tracks.push_back(post(3, 1.0, 3.0));        // 72 degrees left, outside the 45 degree view: kept
  tracks.push_back(post(4, 2.0, -1.0));       // in front, in columns with no data: kept
  tracks.push_back(post(6, 0.2, 0.0));        // nearer than the depth bins begin: kept
  REQUIRE(rig.frame(empty, rig_pose(0.0), tracks) == Status::Ok);
  REQUIRE(rig.map->info().num_cells == 5);

  sim::Scene scene;
  add_wall(scene, 4.0, -0.3, 5.0);            // left of y = -0.3 only: the right side has no data
  REQUIRE(rig.frame(scene, rig_pose(0.1)) != Status::InvalidInput);
  CHECK(rig.cell_at(2.0, 0.0) == nullptr);
  CHECK(rig.cell_at(4.6, 0.3) != nullptr);
  CHECK(rig.cell_at(1.0, 3.0) != nullptr);
  CHECK(rig.cell_at(2.0, -1.0) != nullptr);
  CHECK(rig.cell_at(0.2, 0.0) != nullptr);
  CHECK(rig.map->info().num_cleared == 1);
}

TEST_CASE("static map: a cell seen above or below but not at its own height is kept") {
  MapRig rig;
  sim::Scene empty;
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(post(1, 2.0, 0.0, 0.0, 0.8))) == Status::Ok);
  sim::Scene scene;
  add_wall(scene, 4.0, -2.0, 2.0, 2.0, 3.0);  // only above 2 m: the cell's rows see nothing
  REQUIRE(rig.frame(scene, rig_pose(0.1)) != Status::InvalidInput);
  CHECK(rig.cell_at(2.0, 0.0) != nullptr);
  CHECK(rig.map->info().num_cleared == 0);
  sim::Scene full;
  add_wall(full, 4.0, -2.0, 2.0, 0.0, 3.0);
  REQUIRE(rig.frame(full, rig_pose(0.2)) != Status::InvalidInput);
  CHECK(rig.cell_at(2.0, 0.0) == nullptr);
  CHECK(rig.map->info().num_cleared == 1);
}

TEST_CASE("static map: a cell just in front of the return, within the margin, is kept") {
  MapRig rig;
  sim::Scene empty;
  REQUIRE(rig.frame(empty, rig_pose(0.0), one_track(post(1, 3.6, 0.0))) == Status::Ok);
  sim::Scene scene;
  add_wall(scene, 4.0, -2.0, 2.0);  // the cell's far side ~3.75 m + 0.3 m margin > 4.0 m
  REQUIRE(rig.frame(scene, rig_pose(0.1)) != Status::InvalidInput);
  CHECK(rig.cell_at(3.6, 0.0) != nullptr);
}

TEST_CASE("static map: aliased slots go to the cell nearer the MAV") {
  StaticMapParams p;
  p.window_side_cells = 8;  // 1.2 m window: cells 1.2 m apart share a slot
  MapRig rig(p);
  sim::Scene empty;
  const double s = p.cell_size_m;
  const double x_a = 3.5 * s, x_b = 11.5 * s;  // keys 3 and 11: the same slot
  REQUIRE(rig.map->slot_of(3, 0) == rig.map->slot_of(11, 0));
  REQUIRE(rig.frame(empty, rig_pose(0.0, Vec3(0, 0, 1.2)), one_track(post(1, x_a, 0.05))) == Status::Ok);
  // B is farther from the MAV at the origin: rejected, A stays.
  CHECK(rig.frame(empty, rig_pose(0.1, Vec3(0, 0, 1.2)), one_track(post(2, x_b, 0.05))) ==
        Status::CapacityExceeded);
  CHECK(rig.map->info().num_rejected == 1);
  CHECK(rig.cell_at(x_a, 0.05) != nullptr);
  CHECK(rig.cell_at(x_b, 0.05) == nullptr);
  // The MAV moves on past both: B is nearer now and takes the slot, A is evicted.
  REQUIRE(rig.frame(empty, rig_pose(0.2, Vec3(2.5, 0, 1.2)), one_track(post(2, x_b, 0.05))) ==
          Status::Ok);
  CHECK(rig.map->info().num_evicted == 1);
  CHECK(rig.cell_at(x_a, 0.05) == nullptr);
  REQUIRE(rig.cell_at(x_b, 0.05) != nullptr);
  CHECK(rig.cell_at(x_b, 0.05)->hits == 1);  // a fresh cell, nothing inherited from A
  CHECK(rig.map->info().num_cells == 1);
  // Negative keys wrap into the same array.
  REQUIRE(rig.frame(empty, rig_pose(0.3, Vec3(-2, -2, 1.2)), one_track(post(3, -2.0, -2.0))) ==
          Status::Ok);
  CHECK(rig.cell_at(-2.0, -2.0) != nullptr);
}

TEST_CASE("static map: boxes_near is nearest first, within the radius, at most its capacity") {
  MapRig rig;
  sim::Scene empty;
  TrackList tracks;  // three 2 m x 2 m footprints: ~530 cells
  tracks.push_back(static_track(1, Vec3(3.0, 0.0, 0.9), Vec3(2.0, 2.0, 1.8)));
  tracks.push_back(static_track(2, Vec3(-2.0, 3.0, 0.9), Vec3(2.0, 2.0, 1.8)));
  tracks.push_back(static_track(3, Vec3(0.0, -3.5, 0.5), Vec3(2.0, 2.0, 1.0)));
  REQUIRE(rig.frame(empty, rig_pose(0.0), tracks) == Status::Ok);
  REQUIRE(rig.frame(empty, rig_pose(0.1), tracks) == Status::Ok);
  const StaticMap& map = *rig.map;
  REQUIRE(map.info().num_reported > kMaxStaticBoxes);
  const Vec3 p(0.3, -0.2, 1.0);
  auto distance = [&](const StaticBox& b) {
    const double dx = std::fmax(0.0, std::fmax(b.min_w.x() - p.x(), p.x() - b.max_w.x()));
    const double dy = std::fmax(0.0, std::fmax(b.min_w.y() - p.y(), p.y() - b.max_w.y()));
    return std::hypot(dx, dy);
  };

  StaticBoxList boxes;
  REQUIRE(map.boxes_near(p, 100.0, &boxes) == Status::CapacityExceeded);
  REQUIRE(boxes.size() == kMaxStaticBoxes);
  for (int i = 1; i < boxes.size(); ++i) CHECK(distance(boxes[i - 1]) <= distance(boxes[i]));
  // The nearest were kept: no reported cell left out is nearer than the farthest kept.
  const double farthest_kept = distance(boxes.back());
  int nearer_left_out = 0;
  for (int i = 0; i < map.slot_count(); ++i) {
    if (!map.reported(map.slot(i))) continue;
    bool kept = false;
    for (const StaticBox& b : boxes) kept = kept || b.id == i;
    if (!kept && distance(map.box_of(map.slot(i), i)) < farthest_kept) ++nearer_left_out;
  }
  CHECK(nearer_left_out == 0);

  // A radius that holds fewer: all of them, and only those.
  REQUIRE(map.boxes_near(p, 2.2, &boxes) == Status::Ok);
  REQUIRE_FALSE(boxes.empty());
  int within = 0;
  for (int i = 0; i < map.slot_count(); ++i)
    if (map.reported(map.slot(i)) && distance(map.box_of(map.slot(i), i)) <= 2.2) ++within;
  CHECK(boxes.size() == within);
  for (const StaticBox& b : boxes) {
    CHECK(distance(b) <= 2.2);
    CHECK(b.min_w.z() == Approx(0.0));
  }

  // Invalid queries leave the list as it was.
  const int before = boxes.size();
  CHECK(map.boxes_near(Vec3(NAN, 0, 0), 1.0, &boxes) == Status::InvalidInput);
  CHECK(map.boxes_near(p, 0.0, &boxes) == Status::InvalidInput);
  CHECK(map.boxes_near(p, INFINITY, &boxes) == Status::InvalidInput);
  CHECK(map.boxes_near(p, 1.0, nullptr) == Status::InvalidInput);
  CHECK(boxes.size() == before);
}

TEST_CASE("static map: every invalid input is refused and changes nothing") {
  MapRig rig;
  sim::Scene empty;
  REQUIRE(rig.frame(empty, rig_pose(1.0), one_track(post(1, 2.0, 0.0))) == Status::Ok);
  const StaticMapInfo info = rig.map->info();
  auto unchanged = [&] {
    const StaticCell* c = rig.cell_at(2.0, 0.0);
    return c != nullptr && c->hits == 1 && c->last_seen_t_s == 1.0 &&
           rig.map->info().frames == info.frames && rig.map->info().t_s == info.t_s &&
           rig.map->info().num_cells == 1;
  };
  const TrackList track = one_track(post(1, 2.0, 0.0));
  const DepthImageView view = rig.image.view(2.0);
  const UDepthMap& u_map = rig.detector->u_map();
  const DepthBins& bins = rig.detector->depth_bins();
  const DetectionList none;
  auto update = [&](const DepthImageView& v, const CameraIntrinsics& k, const DetectionList& d,
                    const TrackList& t, const PoseEstimate& pose) {
    return rig.map->update(v, k, u_map, bins, d, t, pose);
  };

  // Time going backwards.
  CHECK(update(view, rig_intrinsics(), none, track, rig_pose(0.5)) == Status::InvalidInput);
  CHECK(unchanged());
  // Pose: non-unit quaternion, non-finite position, non-SPD covariance, beyond the map's range.
  PoseEstimate pose = rig_pose(2.0);
  pose.q_wb.coeffs() *= 2.0;
  CHECK(update(view, rig_intrinsics(), none, track, pose) == Status::InvalidInput);
  pose = rig_pose(2.0);
  pose.p_w.x() = NAN;
  CHECK(update(view, rig_intrinsics(), none, track, pose) == Status::InvalidInput);
  pose = rig_pose(2.0);
  pose.sigma_p_w = -Mat3::Identity();
  CHECK(update(view, rig_intrinsics(), none, track, pose) == Status::InvalidInput);
  pose = rig_pose(2.0, Vec3(2.0 * kMaxStaticMapCoordinateM, 0.0, 1.0));
  CHECK(update(view, rig_intrinsics(), none, track, pose) == Status::InvalidInput);
  pose = rig_pose(INFINITY);
  CHECK(update(view, rig_intrinsics(), none, track, pose) == Status::InvalidInput);
  CHECK(unchanged());
  // Intrinsics and frame.
  CHECK(update(view, CameraIntrinsics{0.0, 430.0, 424.0, 240.0}, none, track, rig_pose(2.0)) ==
        Status::InvalidInput);
  DepthImageView bad = view;
  bad.data = nullptr;
  CHECK(update(bad, rig_intrinsics(), none, track, rig_pose(2.0)) == Status::InvalidInput);
  bad = view;
  bad.width = 640;  // not the U-map's image
  bad.stride = 848;
  CHECK(update(bad, rig_intrinsics(), none, track, rig_pose(2.0)) == Status::InvalidInput);
  CHECK(unchanged());
  // Non-finite detections and tracks.
  DetectionList detections;
  detections.push_back(Detection{});
  detections[0].structure = true;
  detections[0].size_w.z() = NAN;
  CHECK(update(view, rig_intrinsics(), detections, track, rig_pose(2.0)) == Status::InvalidInput);
  TrackList tracks = track;
  tracks[0].x(kTrackS) = INFINITY;
  CHECK(update(view, rig_intrinsics(), none, tracks, rig_pose(2.0)) == Status::InvalidInput);
  tracks = track;
  tracks[0].yaw_w = NAN;
  CHECK(update(view, rig_intrinsics(), none, tracks, rig_pose(2.0)) == Status::InvalidInput);
  CHECK(unchanged());
  // A U-map never built (a fresh detector) does not belong to the frame.
  UDepthDetector fresh;
  CHECK(rig.map->update(view, rig_intrinsics(), fresh.u_map(), fresh.depth_bins(), none, track,
                        rig_pose(2.0)) == Status::InvalidInput);
  CHECK(unchanged());
  // And a valid one goes through.
  CHECK(update(view, rig_intrinsics(), none, track, rig_pose(2.0)) == Status::Ok);
  CHECK(rig.cell_at(2.0, 0.0)->hits == 2);
}

TEST_CASE("static map: reset forgets the cells and the time") {
  MapRig rig;
  sim::Scene empty;
  REQUIRE(rig.frame(empty, rig_pose(5.0), one_track(post(1, 2.0, 0.0))) == Status::Ok);
  rig.map->reset();
  CHECK(rig.cell_at(2.0, 0.0) == nullptr);
  CHECK(rig.frame(empty, rig_pose(1.0)) == Status::Ok);  // earlier than before the reset
}

TEST_CASE("static map: updates and queries allocate nothing") {
  MapRig rig;
  sim::Scene scene;
  scene.add_room(-2.0, 8.0, -1.5, 1.5, 3.0);
  add_wall(scene, 3.0, 0.2, 1.5);
  const TrackList tracks = one_track(static_track(1, Vec3(2.0, -0.8, 0.9), Vec3(0.5, 0.5, 1.8)));
  rig.render(scene, rig_pose(0.0), true, 3);
  StaticBoxList boxes;
  long reported = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (int f = 0; f < 300; ++f) {
      const PoseEstimate pose = rig_pose(f / 60.0);
      rig.update(pose, tracks);
      rig.map->boxes_near(pose.p_w, rig.map->params().query_radius_m, &boxes);
      reported += rig.map->info().num_reported;
    }
  });
  CHECK(reported > 0);
  CHECK_FALSE(boxes.empty());
}

TEST_CASE("static map: identical inputs give identical maps") {
  REQUIRE_DETERMINISTIC([](ByteRecorder& out) {
    MapRig rig;
    sim::Scene scene;
    scene.add_room(-2.0, 8.0, -1.5, 1.5, 3.0);
    scene.add_box(Vec3(3.0, 0.5, 0.4), Vec3(0.8, 0.8, 0.8));
    const TrackList tracks = one_track(static_track(1, Vec3(2.0, -0.8, 0.9), Vec3(0.5, 0.5, 1.8)));
    StaticBoxList boxes;
    for (int f = 0; f < 30; ++f) {
      const PoseEstimate pose = rig_pose(f / 30.0, Vec3(0.05 * f, 0.0, 1.2), 0.02 * f);
      out.add(rig.frame(scene, pose, tracks, true, 100 + f));
      out.add(rig.map->info().num_cells);
      out.add(rig.map->info().num_cleared);
      out.add(rig.map->boxes_near(pose.p_w, 4.0, &boxes));
      for (const StaticBox& b : boxes) {
        out.add(b.min_w);
        out.add(b.max_w);
        out.add(b.id);
      }
    }
    for (int i = 0; i < rig.map->slot_count(); ++i) {
      const StaticCell& c = rig.map->slot(i);
      out.add(c.occupied);
      out.add(c.ix);
      out.add(c.iy);
      out.add(c.z_min_m);
      out.add(c.z_max_m);
      out.add(c.hits);
      out.add(c.last_seen_t_s);
    }
  });
}

TEST_CASE("static map: a cell's occupied part is the mean of its frames' extents, not their union") {
  // A jamb's edge at y = 0.25 in the cell [0.2, 0.3) (its face at x = 3 maps to the cell in
  // front, at the depth bin's centre), seen in frames whose pose error moves it
  // by +-0.02 m in turn: the union of the frames would end at the edge + 0.02 m, the mean ends
  // at the edge (both grown by point_extent_m).
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  add_wall(scene, 3.0, -2.0, 0.25);
  double hi_first = 0.0;
  for (int f = 0; f < 20; ++f) {
    const double error = f % 2 == 0 ? 0.02 : -0.02;
    PoseEstimate pose = rig_pose(f / 30.0, Vec3(0.0, error, 1.2));
    // The scene is rendered from the true pose; the map gets the estimate with its error.
    rig.render(scene, rig_pose(f / 30.0), false, 1);
    REQUIRE(rig.update(pose, {}) != Status::InvalidInput);
    if (f == 0) {
      REQUIRE(rig.cell_at(2.95, 0.25) != nullptr);
      hi_first = rig.cell_at(2.95, 0.25)->y_hi_m;
    }
  }
  const StaticCell* edge = rig.cell_at(2.95, 0.25);
  REQUIRE(edge != nullptr);
  // The first frame's (error +0.02 m) extent, then the mean of +-0.02 m: 0.02 m less.
  CHECK(edge->y_hi_m == Approx(hi_first - 0.02).margin(0.003));
  CHECK(edge->y_hi_m <= 0.25 + 0.01);
  CHECK(edge->y_hi_m >= 0.25 - 0.03);
}

TEST_CASE("static map: a box's sigma is the pose's over the frames that saw it") {
  // A wall face on at 3 m, seen from poses with sigma_p 0.04 m for the first ten frames, then
  // 0.08 m: the cell's pose variance is the running mean of the frames' (weight 1 / frames up
  // to extent_memory_frames), and boxes_near reports its square root.
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  add_wall(scene, 3.0, -1.0, 1.0);
  double expected_var = 0.0;
  for (int f = 0; f < 20; ++f) {
    PoseEstimate pose = rig_pose(f / 30.0);
    const double sigma = f < 10 ? 0.04 : 0.08;
    pose.sigma_p_w = Mat3::Identity() * sigma * sigma;
    pose.sigma_p_w(2, 2) = 1.0;  // the vertical does not count: the faces that matter are walls
    REQUIRE(rig.frame(scene, pose) == Status::Ok);
    const int frames = std::min(f + 1, rig.map->params().extent_memory_frames);
    expected_var += (sigma * sigma - expected_var) / frames;
  }
  const StaticCell* cell = rig.cell_at(2.95, 0.05);
  REQUIRE(cell != nullptr);
  REQUIRE(cell->hits == 20);
  CHECK(cell->pose_var_m2 == Approx(expected_var).epsilon(1e-12));
  StaticBoxList boxes;
  REQUIRE(rig.map->boxes_near(Vec3(0.0, 0.0, 1.2), 4.0, &boxes) == Status::Ok);
  REQUIRE(!boxes.empty());
  for (const StaticBox& b : boxes) {
    INFO("box at " << b.min_w.transpose());
    CHECK(b.sigma_m == Approx(std::sqrt(expected_var)).epsilon(1e-6));
  }
}

TEST_CASE("static map: structure_cells_around tells a wall's end from a pillar") {
  MapRig rig;
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  add_wall(scene, 3.0, -2.0, 0.0);                               // a wall ending at y = 0, 3 m ahead
  scene.add_box(Vec3(2.5, 1.5, 1.5), Vec3(0.4, 0.4, 3.0));       // a pillar, floor to ceiling
  for (int f = 0; f < 3; ++f) REQUIRE(rig.frame(scene, rig_pose(f / 30.0)) != Status::InvalidInput);
  const StaticMap& map = *rig.map;
  // The pillar is a structure (taller than structure_min_height_m): its cells are structure.
  const StaticCell* pillar = rig.cell_at(2.25, 1.5);  // its face at x = 2.3
  REQUIRE(pillar != nullptr);
  CHECK(pillar->from_structure);
  // A track on the pillar (0.4 m): its structure cells (its face and the side the camera sees)
  // lie inside its own footprint grown by the gap only.
  CHECK(map.structure_cells_around(Vec3(2.5, 1.5, 0.9), 0.2 + 0.15, 0.2 + 0.6) < 4);
  // A track on the wall's last 0.4 m: the wall goes on beside it.
  CHECK(map.structure_cells_around(Vec3(3.05, -0.2, 0.9), 0.2 + 0.15, 0.2 + 0.6) >= 4);
  // Nothing there at all.
  CHECK(map.structure_cells_around(Vec3(1.0, 3.0, 0.9), 0.35, 0.8) == 0);
  // Bad input: none.
  CHECK(map.structure_cells_around(Vec3(NAN, 0.0, 0.0), 0.35, 0.8) == 0);
  CHECK(map.structure_cells_around(Vec3(3.05, -0.2, 0.9), 0.8, 0.35) == 0);
}
