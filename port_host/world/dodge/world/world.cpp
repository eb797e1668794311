#include "dodge/world/world.hpp"

#include <algorithm>

#include "dodge/world/separation.hpp"

namespace dodge::world {

const char* to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::Box: return "box";
    case ObstacleKind::Cylinder: return "cylinder";
    case ObstacleKind::Walker: return "walker";
  }
  return "unknown";
}

World::World(const Scenario& scenario) : scenario_(scenario), statics_(scenario.static_obstacles) {
  for (const WalkerSpec& w : scenario.walkers) walkers_.emplace_back(w);
}

std::vector<ObstacleState> World::obstacles_at(double t_s) const {
  std::vector<ObstacleState> out;
  obstacles_at(t_s, out);
  return out;
}

void World::obstacles_at(double t_s, std::vector<ObstacleState>& out) const {
  out.clear();
  int id = 0;
  for (const StaticObstacleSpec& s : statics_) {
    ObstacleState o;
    o.id = id++;
    o.center = s.center;
    o.yaw_rad = s.yaw_rad;
    if (s.kind == StaticKind::Box) {
      o.kind = ObstacleKind::Box;
      o.extent = s.size;
    } else {
      o.kind = ObstacleKind::Cylinder;
      o.extent = Vec3(s.radius_m, s.radius_m, s.height_m);
    }
    out.push_back(o);
  }
  for (const Walker& w : walkers_) {
    const WalkerState ws = w.state_at(t_s);
    ObstacleState o;
    o.id = id++;
    o.kind = ObstacleKind::Walker;
    o.center = ws.center;
    o.velocity = ws.velocity;
    o.extent = w.spec().semi_axes;
    o.yaw_rad = ws.yaw_rad;
    out.push_back(o);
  }
}

double World::separation(const ObstacleState& o, const Vec3& p_w) {
  switch (o.kind) {
    case ObstacleKind::Box: return distance_to_box(p_w, o.center, o.extent, o.yaw_rad);
    case ObstacleKind::Cylinder: return distance_to_cylinder(p_w, o.center, o.extent.x(), o.extent.z());
    case ObstacleKind::Walker: return distance_to_ellipsoid(p_w, o.center, o.extent, o.yaw_rad);
  }
  return 0.0;
}

double World::wall_clearance(const Vec3& p_w) const {
  const Vec3 lo = p_w - scenario_.bounds_min, hi = scenario_.bounds_max - p_w;
  return std::min(lo.minCoeff(), hi.minCoeff());
}

double World::side_wall_clearance(const Vec3& p_w) const {
  const Vec3 lo = p_w - scenario_.bounds_min, hi = scenario_.bounds_max - p_w;
  return std::min(lo.head<2>().minCoeff(), hi.head<2>().minCoeff());
}

}  // namespace dodge::world
