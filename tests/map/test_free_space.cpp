// FreeSpace (core/dodge/map/free_space.hpp): the space the depth images saw free at the
// camera's height, against rendered scenes with known answers (a wall, a doorway, a corner),
// its frontier for the MPC, the ring's slot rule, validation, no allocation and determinism.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <random>

#include "dodge/map/free_space.hpp"
#include "map/map_rig.hpp"
#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

// The rig's camera at 1.2 m looking along +x, one frame of scene into free_space.
Status see(FreeSpace& free_space, sim::DepthImage& image, const sim::Scene& scene,
           const PoseEstimate& pose) {
  sim::DepthNoise noise;
  noise.enabled = false;
  std::mt19937_64 rng(1);
  REQUIRE(sim::render(scene, rig_intrinsics(), pose, noise, rng, image) == Status::Ok);
  return free_space.update(image.view(pose.t_s), rig_intrinsics(), pose);
}

sim::Scene with_floor() {
  sim::Scene scene;
  scene.add_plane(Vec3::Zero(), Vec3::UnitZ());
  return scene;
}

// The rig's horizontal half-FOV: 424 px / 430 px.
const double kHalfFov = std::atan(424.0 / 430.0);

}  // namespace

TEST_CASE("free space: a wall ahead is free up to its face, nothing behind it or outside the view") {
  auto free_space = std::make_unique<FreeSpace>();
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::Scene scene = with_floor();
  scene.add_box(Vec3(3.1, 0.0, 1.5), Vec3(0.2, 10.0, 3.0));  // face at x = 3
  REQUIRE(see(*free_space, image, scene, rig_pose(0.0)) == Status::Ok);
  const FreeSpace& fs = *free_space;
  CHECK(fs.info().num_rays == kRigWidth / fs.params().column_step_px);
  // Along the view up to the face less end_margin_m (2.95 m: the cell 2.9..3.0 is marked).
  for (double x = 0.05; x < 2.9; x += 0.1) CHECK(fs.seen_free(x, 0.0));
  CHECK(fs.seen_free(2.95, 0.0));
  CHECK_FALSE(fs.seen_free(3.05, 0.0));
  CHECK_FALSE(fs.seen_free(3.5, 0.0));
  // Inside the view near its edge, and just outside it, at 2 m.
  const double edge_y = 2.0 * std::tan(kHalfFov);
  CHECK(fs.seen_free(2.0, edge_y - 0.25));
  CHECK_FALSE(fs.seen_free(2.0, edge_y + 0.25));
  CHECK_FALSE(fs.seen_free(2.0, -edge_y - 0.25));
  // Behind the camera only the MAV's own disc.
  CHECK(fs.seen_free(-0.3, 0.0));
  CHECK_FALSE(fs.seen_free(-0.8, 0.0));
}

TEST_CASE("free space: through a doorway the rays go on beyond the wall, up to the range") {
  auto free_space = std::make_unique<FreeSpace>();
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::Scene scene = with_floor();
  // A wall at x = 3 (face) with a door 1.2 m wide and 2.1 m high at y in [-0.6, 0.6].
  scene.add_box(Vec3(3.1, -3.3, 1.5), Vec3(0.2, 5.4, 3.0));
  scene.add_box(Vec3(3.1, 3.3, 1.5), Vec3(0.2, 5.4, 3.0));
  scene.add_box(Vec3(3.1, 0.0, 2.55), Vec3(0.2, 1.2, 0.9));
  scene.add_box(Vec3(8.1, 0.0, 1.5), Vec3(0.2, 20.0, 3.0));  // far wall, beyond the 5 m range
  REQUIRE(see(*free_space, image, scene, rig_pose(0.0)) == Status::Ok);
  const FreeSpace& fs = *free_space;
  for (double x = 0.05; x < 4.9; x += 0.1) CHECK(fs.seen_free(x, 0.0));
  CHECK_FALSE(fs.seen_free(5.15, 0.0));  // the range ends the ray
  CHECK(fs.seen_free(4.0, 0.3));         // in the door's cone beyond it
  CHECK_FALSE(fs.seen_free(4.0, 1.5));   // behind the wall
  CHECK_FALSE(fs.seen_free(3.1, 1.0));   // in the wall beside the door
}

TEST_CASE("free space: at a corner the side wall hides what is behind it") {
  auto free_space = std::make_unique<FreeSpace>();
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::Scene scene = with_floor();
  scene.add_box(Vec3(3.1, 0.0, 1.5), Vec3(0.2, 10.0, 3.0));  // ahead, face at x = 3
  scene.add_box(Vec3(2.0, 1.1, 1.5), Vec3(2.0, 0.2, 3.0));   // left, x 1..3, face at y = 1
  REQUIRE(see(*free_space, image, scene, rig_pose(0.0)) == Status::Ok);
  const FreeSpace& fs = *free_space;
  CHECK(fs.seen_free(2.0, 0.0));
  CHECK(fs.seen_free(2.5, 0.85));        // in front of the side wall's face
  CHECK_FALSE(fs.seen_free(2.5, 1.5));   // behind the side wall
  CHECK_FALSE(fs.seen_free(2.0, 1.1));   // in it
  CHECK(fs.seen_free(0.8, 0.7));         // before its near end, inside the view
}

TEST_CASE("free space: a floor alone proves the band free as far as its rays stay in it") {
  auto free_space = std::make_unique<FreeSpace>();
  sim::DepthImage image(kRigWidth, kRigHeight);
  // Only the floor, no wall: the rays above the horizon return nothing (no data), those below
  // meet the floor beyond the band (1.2 m below the camera, the band 0.4 m); the rows nearest
  // the horizon leave the band at the range.
  REQUIRE(see(*free_space, image, with_floor(), rig_pose(0.0)) == Status::Ok);
  const FreeSpace& fs = *free_space;
  CHECK(fs.seen_free(4.0, 0.0));
  CHECK_FALSE(fs.seen_free(5.3, 0.0));
  // The camera pitched down by 40 degrees: its highest ray points 11 degrees down and leaves
  // the band 0.4 / tan(11 deg) = 2.06 m out; farther is not proved free.
  auto pitched = std::make_unique<FreeSpace>();
  PoseEstimate pose = rig_pose(0.0);
  pose.q_wb = quaternion_from_euler(EulerZyx{0.0, 40.0 * M_PI / 180.0, 0.0});
  REQUIRE(see(*pitched, image, with_floor(), pose) == Status::Ok);
  CHECK(pitched->seen_free(1.5, 0.0));
  CHECK_FALSE(pitched->seen_free(2.3, 0.0));
}

TEST_CASE("free space: the frontier is the never-seen cells bordering the seen-free ones") {
  auto free_space = std::make_unique<FreeSpace>();
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::Scene scene = with_floor();
  scene.add_box(Vec3(3.1, 0.0, 1.5), Vec3(0.2, 10.0, 3.0));
  const Vec3 mav(0.0, 0.0, 1.2);
  const double radius = 2.5, half_height = 10.0;
  StaticBoxList boxes;
  // Before the first frame: nothing is known, no frontier.
  REQUIRE(free_space->frontier_boxes_near(mav, radius, half_height, 96, &boxes) == Status::Ok);
  CHECK(boxes.empty());
  REQUIRE(see(*free_space, image, scene, rig_pose(0.0)) == Status::Ok);
  const FreeSpace& fs = *free_space;
  REQUIRE(fs.frontier_boxes_near(mav, radius, half_height, kMaxStaticBoxes, &boxes) ==
          Status::Ok);
  REQUIRE(boxes.size() > 20);
  const double cell = fs.params().cell_size_m;
  double previous = 0.0;
  bool behind = false, beside = false;
  for (const StaticBox& b : boxes) {
    const Vec3 c = 0.5 * (b.min_w + b.max_w);
    CHECK_FALSE(fs.seen_free(c.x(), c.y()));
    CHECK((fs.seen_free(c.x() - cell, c.y()) || fs.seen_free(c.x() + cell, c.y()) ||
           fs.seen_free(c.x(), c.y() - cell) || fs.seen_free(c.x(), c.y() + cell)));
    CHECK(b.max_w.x() - b.min_w.x() == Approx(cell));
    CHECK(b.min_w.z() == mav.z() - half_height);
    CHECK(b.max_w.z() == mav.z() + half_height);
    CHECK(b.id >= kFrontierBoxIdBase);
    // Nearest first, all within the radius.
    const double dx = std::fmax(0.0, std::fmax(b.min_w.x() - mav.x(), mav.x() - b.max_w.x()));
    const double dy = std::fmax(0.0, std::fmax(b.min_w.y() - mav.y(), mav.y() - b.max_w.y()));
    const double d = std::hypot(dx, dy);
    CHECK(d >= previous);
    CHECK(d <= radius);
    previous = d;
    behind = behind || c.x() < -0.3;                        // round the own disc
    beside = beside || (c.x() > 1.0 && std::fabs(c.y()) > 1.0);  // the view's edges
  }
  CHECK(behind);
  CHECK(beside);
  // At capacity: the nearest kept, CapacityExceeded; out's room counts too.
  StaticBoxList five;
  REQUIRE(fs.frontier_boxes_near(mav, radius, half_height, 5, &five) == Status::CapacityExceeded);
  REQUIRE(five.size() == 5);
  for (int i = 0; i < 5; ++i) CHECK(five[i].id == boxes[i].id);
  StaticBoxList full;
  while (full.size() < kMaxStaticBoxes - 3) full.push_back(StaticBox{});
  CHECK(fs.frontier_boxes_near(mav, radius, half_height, 96, &full) == Status::CapacityExceeded);
  CHECK(full.size() == kMaxStaticBoxes);
  // Refused: out untouched.
  StaticBoxList untouched;
  CHECK(fs.frontier_boxes_near(Vec3(NAN, 0, 0), radius, half_height, 9, &untouched) ==
        Status::InvalidInput);
  CHECK(fs.frontier_boxes_near(mav, 0.0, half_height, 9, &untouched) == Status::InvalidInput);
  CHECK(fs.frontier_boxes_near(mav, 7.0, half_height, 9, &untouched) == Status::InvalidInput);
  CHECK(fs.frontier_boxes_near(mav, radius, 0.0, 9, &untouched) == Status::InvalidInput);
  CHECK(untouched.empty());
}

TEST_CASE("free space: cells are forgotten after keep_time_s; a slot goes to the nearer key") {
  FreeSpaceParams params;
  params.keep_time_s = 1.0;
  auto free_space = std::make_unique<FreeSpace>(params);
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::Scene scene = with_floor();
  scene.add_box(Vec3(3.1, 0.0, 1.5), Vec3(0.2, 10.0, 3.0));
  REQUIRE(see(*free_space, image, scene, rig_pose(0.0)) == Status::Ok);
  CHECK(free_space->seen_free(2.0, 0.0));
  // Turned round: the old view is kept for keep_time_s, then forgotten.
  const PoseEstimate back = rig_pose(0.5, Vec3(0.0, 0.0, 1.2), M_PI);
  REQUIRE(see(*free_space, image, scene, back) == Status::Ok);
  CHECK(free_space->seen_free(2.0, 0.0));
  CHECK(free_space->seen_free(-2.0, 0.0));  // no wall behind: free to the range
  REQUIRE(see(*free_space, image, scene, rig_pose(1.01, Vec3(0.0, 0.0, 1.2), M_PI)) == Status::Ok);
  CHECK_FALSE(free_space->seen_free(2.0, 0.0));
  CHECK(free_space->seen_free(-2.0, 0.0));
  // 12.8 m away (one window side): the same slot, the camera's neighbourhood keeps it.
  const double side_m = free_space->params().window_side_cells * free_space->params().cell_size_m;
  CHECK_FALSE(free_space->seen_free(-2.0 + side_m, 0.0));
  CHECK(free_space->info().num_rejected == 0);
}

TEST_CASE("free space: invalid input is refused and changes nothing; a repeated time is a duplicate") {
  FreeSpaceParams bad;
  bad.keep_time_s = 0.0;
  CHECK(FreeSpace(bad).init_status() == Status::InvalidInput);
  FreeSpaceParams too_wide;
  too_wide.frontier_radius_m = 6.5;  // its square does not fit the 12.8 m window
  CHECK(validate(too_wide) == Status::InvalidInput);
  CHECK(validate(FreeSpaceParams{}) == Status::Ok);

  auto free_space = std::make_unique<FreeSpace>();
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::Scene scene = with_floor();
  scene.add_box(Vec3(3.1, 0.0, 1.5), Vec3(0.2, 10.0, 3.0));
  REQUIRE(see(*free_space, image, scene, rig_pose(1.0)) == Status::Ok);
  const long frames = free_space->info().frames;
  const DepthImageView view = image.view(1.0);
  PoseEstimate pose = rig_pose(2.0, Vec3(0.0, 2.0, 1.2), M_PI / 2);
  CHECK(free_space->update(DepthImageView{}, rig_intrinsics(), pose) == Status::InvalidInput);
  CameraIntrinsics k = rig_intrinsics();
  k.fx = 0.0;
  CHECK(free_space->update(view, k, pose) == Status::InvalidInput);
  PoseEstimate unnormalised = pose;
  unnormalised.q_wb.coeffs() *= 2.0;
  CHECK(free_space->update(view, rig_intrinsics(), unnormalised) == Status::InvalidInput);
  PoseEstimate far = pose;
  far.p_w.x() = 2.0 * kMaxFreeSpaceCoordinateM;
  CHECK(free_space->update(view, rig_intrinsics(), far) == Status::InvalidInput);
  CHECK(free_space->update(view, rig_intrinsics(), rig_pose(0.5)) == Status::InvalidInput);
  // A repeated time: Ok, nothing marked.
  CHECK(free_space->update(view, rig_intrinsics(), rig_pose(1.0, Vec3(0.0, 2.0, 1.2), M_PI / 2)) ==
        Status::Ok);
  CHECK(free_space->info().frames == frames);
  CHECK_FALSE(free_space->seen_free(0.0, 3.0));
  CHECK(free_space->seen_free(2.0, 0.0));
  CHECK_FALSE(free_space->seen_free(NAN, 0.0));
}

TEST_CASE("free space: updates and frontier queries allocate nothing and are deterministic") {
  sim::Scene scene = with_floor();
  scene.add_box(Vec3(3.1, -1.5, 1.5), Vec3(0.2, 3.0, 3.0));
  scene.add_box(Vec3(2.0, 1.0, 0.9), Vec3(0.5, 0.5, 1.8));
  sim::DepthImage image(kRigWidth, kRigHeight);
  sim::DepthNoise noise;  // noisy
  std::vector<sim::DepthImage> frames;
  std::vector<PoseEstimate> poses;
  for (int f = 0; f < 6; ++f) {
    poses.push_back(rig_pose(f / 60.0, Vec3(0.1 * f, 0.05 * f, 1.2), 0.1 * f));
    std::mt19937_64 rng(10 + f);
    REQUIRE(sim::render(scene, rig_intrinsics(), poses.back(), noise, rng, image) == Status::Ok);
    frames.push_back(image);
  }
  auto record = [&](ByteRecorder& out) {
    auto fs = std::make_unique<FreeSpace>();
    StaticBoxList boxes;
    Status s[6];
    Status q = Status::Ok;
    REQUIRE_NO_ALLOCATIONS({
      for (int f = 0; f < 6; ++f) s[f] = fs->update(frames[f].view(poses[f].t_s), rig_intrinsics(), poses[f]);
      q = fs->frontier_boxes_near(poses[5].p_w, 2.5, 10.0, 96, &boxes);
    });
    for (const Status st : s) REQUIRE(st == Status::Ok);
    REQUIRE(q != Status::InvalidInput);
    for (int i = 0; i < fs->slot_count(); ++i) {
      const FreeCell& c = fs->slot(i);
      out.add(c.valid);
      out.add(c.ix);
      out.add(c.iy);
      out.add(c.seen_free_t_s);
    }
    for (const StaticBox& b : boxes) {
      out.add(b.min_w);
      out.add(b.max_w);
      out.add(b.id);
    }
  };
  ByteRecorder a, b;
  record(a);
  record(b);
  CHECK(first_difference(a, b) == -1);
}
