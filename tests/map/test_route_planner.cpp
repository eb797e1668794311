// RoutePlanner (core/dodge/map/route_planner.hpp): the waypoint it hands the MPC round what the
// static map holds. Maps are made of settled static tracks' footprints seen in an empty scene
// (no depth data, so nothing is cleared).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "dodge/map/route_planner.hpp"
#include "map/map_rig.hpp"
#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

// A wall segment as settled static tracks (at most 3 m of footprint each), from (x, y0) to
// (x, y1), 0.2 m thick, z from z_lo to z_hi.
void add_wall_tracks(TrackList* tracks, double x, double y0, double y1, double z_lo = 0.0,
                     double z_hi = 2.4) {
  const double length = y1 - y0;
  const int pieces = static_cast<int>(std::ceil(length / 3.0));
  for (int i = 0; i < pieces; ++i) {
    const double a = y0 + length * i / pieces, b = y0 + length * (i + 1) / pieces;
    tracks->push_back(static_track(tracks->size() + 1, Vec3(x, 0.5 * (a + b), 0.5 * (z_lo + z_hi)),
                                   Vec3(0.2, b - a, z_hi - z_lo)));
  }
}

// A map that has seen the tracks in min_hits frames.
void fill(MapRig& rig, const TrackList& tracks) {
  sim::Scene empty;
  for (int f = 0; f < rig.map->params().min_hits; ++f)
    REQUIRE(rig.frame(empty, rig_pose(f / 60.0), tracks) == Status::Ok);
  REQUIRE(rig.map->info().num_reported > 0);
}

// The horizontal distance from p to the nearest reported cell's square.
double map_clearance(const StaticMap& map, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  const double s = map.params().cell_size_m;
  for (int i = 0; i < map.slot_count(); ++i) {
    const StaticCell& c = map.slot(i);
    if (!map.reported(c)) continue;
    const double dx = std::fmax(0.0, std::fmax(c.ix * s - p.x(), p.x() - (c.ix + 1) * s));
    const double dy = std::fmax(0.0, std::fmax(c.iy * s - p.y(), p.y() - (c.iy + 1) * s));
    best = std::fmin(best, std::hypot(dx, dy));
  }
  return best;
}

const Vec3 kStart(0.0, 0.0, 1.2);
const Vec3 kGoal(8.0, 0.0, 1.2);

}  // namespace

TEST_CASE("route parameters: each out-of-range value is refused") {
  CHECK(validate(RouteParams{}) == Status::Ok);
  auto refused = [](auto change) {
    RouteParams p;
    change(p);
    return validate(p) == Status::InvalidInput && RoutePlanner(p).init_status() == Status::InvalidInput;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(refused([](RouteParams& p) { p.window_side_cells = 7; }));
  CHECK(refused([](RouteParams& p) { p.window_side_cells = kMaxRouteSide + 1; }));
  CHECK(refused([](RouteParams& p) { p.blocked_clearance_m = 0.0; }));
  CHECK(refused([&](RouteParams& p) { p.blocked_clearance_m = nan; }));
  CHECK(refused([](RouteParams& p) { p.proximity_m = 0.3; }));  // below the clearance
  CHECK(refused([](RouteParams& p) { p.blocked_cost = 0.5; }));
  CHECK(refused([](RouteParams& p) { p.proximity_cost = -1.0; }));
  CHECK(refused([](RouteParams& p) { p.height_band_m = -0.1; }));
  CHECK(refused([](RouteParams& p) { p.lookahead_m = 0.0; }));
  CHECK(refused([](RouteParams& p) { p.hysteresis = 0.95; }));
  CHECK(refused([](RouteParams& p) { p.unknown_cost = 0.5; }));
}

TEST_CASE("route: an empty map or a clear line gives the goal itself, without a search") {
  MapRig rig;
  RoutePlanner route;
  Vec3 waypoint;
  REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK(waypoint == kGoal);
  CHECK(route.info().direct);
  CHECK(route.info().expanded == 0);
  // A wall beside the line, not across it.
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, 1.0, 3.0);
  fill(rig, tracks);
  REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK(waypoint == kGoal);
  CHECK(route.info().direct);
  CHECK(route.path().empty());
}

TEST_CASE("route: a partition across the line is flown round, never through") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -1.5, 1.5);
  fill(rig, tracks);
  RoutePlanner route;
  Vec3 waypoint;
  REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK_FALSE(route.info().direct);
  CHECK(route.info().expanded > 0);
  // The route clears the wall by the blocked clearance everywhere and goes round one end.
  double max_abs_y = 0.0;
  for (const Vec3& p : route.path()) {
    CHECK(map_clearance(*rig.map, p) >= route.params().blocked_clearance_m - 1e-9);
    max_abs_y = std::fmax(max_abs_y, std::fabs(p.y()));
  }
  CHECK(max_abs_y > 1.5 + route.params().blocked_clearance_m);
  CHECK(route.info().path_length_m > 8.0);
  CHECK(route.info().path_length_m < 12.0);
  // The waypoint: within the lookahead, at the goal's altitude, and off the straight line.
  CHECK((waypoint - kStart).head<2>().norm() <= route.params().lookahead_m + 0.2);
  CHECK(waypoint.z() == kGoal.z());
  CHECK(std::fabs(waypoint.y()) > 0.5);
}

TEST_CASE("route: a wall with a door is passed through the door") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -4.0, 0.9);
  add_wall_tracks(&tracks, 4.0, 2.1, 4.0);
  fill(rig, tracks);
  RoutePlanner route;
  Vec3 waypoint;
  REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK_FALSE(route.info().direct);
  bool through_door = false;
  for (const Vec3& p : route.path())
    if (std::fabs(p.x() - 4.0) < 0.15) through_door = p.y() > 0.9 && p.y() < 2.1;
  CHECK(through_door);
  // A door too narrow for the clearance is a last resort only: the route then goes round the
  // wall's far end, outside this 4 m wall... here the wall spans the window, so it goes
  // through the cheapest blocked cells, and still returns a route.
  MapRig closed;
  TrackList wall;
  add_wall_tracks(&wall, 4.0, -6.0, 6.0);
  fill(closed, wall);
  REQUIRE(route.plan(*closed.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK(route.info().path_cells > 0);
}

TEST_CASE("route: a lintel or a table top outside the flight's height band does not block") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -1.5, 1.5, 2.1, 3.0);  // above 1.2 m + the band
  fill(rig, tracks);
  RoutePlanner route;
  Vec3 waypoint;
  REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK(route.info().direct);
  CHECK(route.info().mapped_cells == 0);
  // The same at the flight's height blocks.
  MapRig low;
  TrackList wall;
  add_wall_tracks(&wall, 4.0, -1.5, 1.5, 0.6, 1.6);
  fill(low, wall);
  REQUIRE(route.plan(*low.map, kStart, kGoal, &waypoint) == Status::Ok);
  CHECK_FALSE(route.info().direct);
}

TEST_CASE("route: a MAV already near a wall gets a route out of the blocked band") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 1.0, -1.5, 1.5);
  fill(rig, tracks);
  RoutePlanner route;
  Vec3 waypoint;
  const Vec3 near_wall(0.75, 0.0, 1.2);  // 0.15 m from the wall's face
  REQUIRE(route.plan(*rig.map, near_wall, kGoal, &waypoint) == Status::Ok);
  CHECK_FALSE(route.info().direct);
  CHECK(route.info().path_cells > 2);
  CHECK(waypoint.allFinite());
  CHECK(map_clearance(*rig.map, waypoint) > 0.0);
}

TEST_CASE("route: a far goal is clamped into the window and the route heads its way") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 3.0, -1.5, 1.5);
  fill(rig, tracks);
  RoutePlanner route;
  Vec3 waypoint;
  const Vec3 far_goal(40.0, 0.0, 1.2);
  REQUIRE(route.plan(*rig.map, kStart, far_goal, &waypoint) == Status::Ok);
  CHECK(route.info().goal_clamped);
  CHECK_FALSE(route.info().direct);
  CHECK(waypoint.x() > 0.0);
  // Past the wall, the clear line to the window's edge sends the MAV to the goal itself.
  REQUIRE(route.plan(*rig.map, Vec3(4.0, 0.0, 1.2), far_goal, &waypoint) == Status::Ok);
  CHECK(waypoint == far_goal);
}

TEST_CASE("route: given the known-free space, the way round goes where the camera has seen") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -1.5, 1.5);
  fill(rig, tracks);
  // The camera saw the +y or the -y side free: from (1, +-2.4) along +x, an empty room.
  sim::Scene floor_only;
  floor_only.add_plane(Vec3::Zero(), Vec3::UnitZ());
  sim::DepthNoise noise;
  noise.enabled = false;
  std::mt19937_64 rng(1);
  sim::DepthImage image(kRigWidth, kRigHeight);
  for (const double side : {1.0, -1.0}) {
    INFO("seen side " << side);
    auto free_space = std::make_unique<FreeSpace>();
    const PoseEstimate pose = rig_pose(0.0, Vec3(1.0, side * 2.4, 1.2));
    REQUIRE(sim::render(floor_only, rig_intrinsics(), pose, noise, rng, image) == Status::Ok);
    REQUIRE(free_space->update(image.view(0.0), rig_intrinsics(), pose) == Status::Ok);
    RoutePlanner route;
    Vec3 waypoint;
    REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint, free_space.get()) == Status::Ok);
    CHECK(route.info().unknown_cells > 0);
    double extreme_y = 0.0;
    for (const Vec3& p : route.path())
      if (std::fabs(p.y()) > std::fabs(extreme_y)) extreme_y = p.y();
    CHECK(extreme_y * side > 1.5);
  }
}

TEST_CASE("route: through a door narrower than twice the clearance the waypoint goes on") {
  // A door 0.8 m wide (y 1.0 .. 1.8) in a wall across a 6.4 m window: every cell of the door
  // is within the blocked clearance of a jamb. The route goes through it, the cheapest blocked
  // cells; the MAV in front of it is given a waypoint beyond the wall, not one held in front of
  // the door.
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -4.0, 1.0);
  add_wall_tracks(&tracks, 4.0, 1.8, 5.0);
  fill(rig, tracks);
  RouteParams params;
  params.window_side_cells = 64;
  RoutePlanner route(params);
  Vec3 waypoint;
  const Vec3 in_front(3.2, 1.4, 1.2);
  REQUIRE(route.plan(*rig.map, in_front, kGoal, &waypoint) == Status::Ok);
  CHECK_FALSE(route.info().direct);
  // Past the blocked band behind the wall (4.1 m + the clearance).
  CHECK(waypoint.x() > 4.1 + route.params().blocked_clearance_m + 0.05);
  // From farther back at an angle too.
  REQUIRE(route.plan(*rig.map, Vec3(2.0, 0.4, 1.2), kGoal, &waypoint) == Status::Ok);
  CHECK(waypoint.x() > 3.0);
}

TEST_CASE("route: the previous route's side is kept round a symmetric partition") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -1.5, 1.5);
  fill(rig, tracks);
  RoutePlanner route;
  Vec3 waypoint;
  REQUIRE(route.plan(*rig.map, kStart, kGoal, &waypoint) == Status::Ok);
  const double side = waypoint.y() > 0.0 ? 1.0 : -1.0;
  // The MAV drifts a little toward the other side: the route stays on its side.
  for (int i = 1; i <= 5; ++i) {
    const Vec3 p(0.1 * i, -side * 0.04 * i, 1.2);
    REQUIRE(route.plan(*rig.map, p, kGoal, &waypoint) == Status::Ok);
    CHECK(waypoint.y() * side > 0.0);
  }
  // Without hysteresis the mirrored drift is free to flip it; reset() forgets the route.
  route.reset();
  CHECK(route.path().empty());
}

TEST_CASE("route: invalid inputs are refused and the goal passed through") {
  MapRig rig;
  RoutePlanner route;
  Vec3 waypoint(1.0, 2.0, 3.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(route.plan(*rig.map, Vec3(nan, 0, 1), kGoal, &waypoint) == Status::InvalidInput);
  CHECK(waypoint == kGoal);
  CHECK(route.plan(*rig.map, kStart, Vec3(1, nan, 1), &waypoint) == Status::InvalidInput);
  CHECK(route.plan(*rig.map, Vec3(2e5, 0, 1), kGoal, &waypoint) == Status::InvalidInput);
  CHECK(route.plan(*rig.map, kStart, kGoal, nullptr) == Status::InvalidInput);
  RouteParams bad;
  bad.lookahead_m = -1.0;
  RoutePlanner refused(bad);
  CHECK(refused.plan(*rig.map, kStart, kGoal, &waypoint) == Status::InvalidInput);
  CHECK(waypoint == kGoal);
}

TEST_CASE("route: plans allocate nothing and identical calls give identical routes") {
  MapRig rig;
  TrackList tracks;
  add_wall_tracks(&tracks, 4.0, -4.0, 0.9);
  add_wall_tracks(&tracks, 4.0, 2.1, 4.0);
  fill(rig, tracks);
  auto route = std::make_unique<RoutePlanner>();
  Vec3 waypoint;
  int routed = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < 20; ++i) {
      route->plan(*rig.map, Vec3(0.1 * i, 0.05 * i, 1.2), kGoal, &waypoint);
      routed += route->info().direct ? 0 : 1;
    }
  });
  CHECK(routed == 20);
  const StaticMap& map = *rig.map;
  REQUIRE_DETERMINISTIC([&map](ByteRecorder& out) {
    auto planner = std::make_unique<RoutePlanner>();
    Vec3 w;
    for (int i = 0; i < 10; ++i) {
      out.add(planner->plan(map, Vec3(0.2 * i, -0.1 * i, 1.2), kGoal, &w));
      out.add(w);
      out.add(planner->info().expanded);
      for (const Vec3& p : planner->path()) out.add(p);
    }
  });
}
