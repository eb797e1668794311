#include "dodge/world/scenario.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/params/yaml_reader.hpp"

namespace dodge::world {
namespace {

using params::MapReader;

bool inside(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
}

void read_world(MapReader r, Scenario& s) {
  s.bounds_min = r.vec3("bounds_min");
  s.bounds_max = r.vec3("bounds_max");
  r.require((s.bounds_max.array() > s.bounds_min.array()).all(), "bounds_max",
            "must be greater than bounds_min on every axis");
  r.finish();
}

void read_geofence(MapReader r, Scenario& s) {
  Geofence& g = s.geofence;
  g.enabled = true;
  g.min_w = r.vec3("min");
  g.max_w = r.vec3("max");
  r.require((g.max_w.array() > g.min_w.array()).all(), "max", "must be greater than min on every axis");
  r.finish();
}

void read_mav(MapReader r, Scenario& s) {
  MavSpec& m = s.mav;
  m.start = r.vec3("start");
  m.start_yaw_rad = deg_to_rad(r.number("start_yaw_deg", 0.0));
  m.goal = r.vec3("goal");
  m.max_speed_mps = r.number("max_speed_mps", m.max_speed_mps);
  m.radius_m = r.number("radius_m", m.radius_m);
  m.goal_tolerance_m = r.number("goal_tolerance_m", m.goal_tolerance_m);
  r.require(inside(m.start, s.bounds_min, s.bounds_max), "start", "must lie inside the world bounds");
  r.require(inside(m.goal, s.bounds_min, s.bounds_max), "goal", "must lie inside the world bounds");
  if (s.geofence.enabled) {
    r.require(inside(m.start, s.geofence.min_w, s.geofence.max_w), "start", "must lie inside the geofence");
    r.require(inside(m.goal, s.geofence.min_w, s.geofence.max_w), "goal", "must lie inside the geofence");
  }
  r.require(m.max_speed_mps > 0.0, "max_speed_mps", "must be > 0");
  r.require(m.radius_m > 0.0, "radius_m", "must be > 0");
  r.require(m.goal_tolerance_m > 0.0, "goal_tolerance_m", "must be > 0");
  r.finish();
}

StaticObstacleSpec read_static(MapReader r) {
  StaticObstacleSpec o;
  const std::string type = r.text("type");
  o.center = r.vec3("center");
  if (type == "box") {
    o.kind = StaticKind::Box;
    o.size = r.vec3("size");
    o.yaw_rad = deg_to_rad(r.number("yaw_deg", 0.0));
    r.require((o.size.array() > 0.0).all(), "size", "every edge must be > 0");
  } else if (type == "cylinder") {
    o.kind = StaticKind::Cylinder;
    o.radius_m = r.number("radius");
    o.height_m = r.number("height");
    r.require(o.radius_m > 0.0, "radius", "must be > 0");
    r.require(o.height_m > 0.0, "height", "must be > 0");
  } else {
    r.fail("type", "expected box or cylinder, got '" + type + "'");
  }
  r.finish();
  return o;
}

WalkerSpec read_walker(MapReader r) {
  WalkerSpec w;
  w.waypoints = r.vec3_list("waypoints");
  w.speed_mps = r.number("speed_mps", w.speed_mps);
  w.semi_axes = r.vec3("semi_axes", w.semi_axes);
  w.loop = r.boolean("loop", w.loop);
  w.start_delay_s = r.number("start_delay_s", w.start_delay_s);
  w.turn_accel_mps2 = r.number("turn_accel_mps2", w.turn_accel_mps2);
  r.require(!w.waypoints.empty(), "waypoints", "needs at least one waypoint");
  r.require(w.speed_mps > 0.0, "speed_mps", "must be > 0");
  r.require((w.semi_axes.array() > 0.0).all(), "semi_axes", "every semi-axis must be > 0");
  r.require(w.start_delay_s >= 0.0, "start_delay_s", "must be >= 0");
  r.require(w.turn_accel_mps2 >= 0.0, "turn_accel_mps2", "must be >= 0 (0: instant turns)");
  r.finish();
  return w;
}

void read_sensor(MapReader r, SensorSpec& s) {
  s.width = r.integer("width", s.width);
  s.height = r.integer("height", s.height);
  s.fx = r.number("fx", s.fx);
  s.fy = r.number("fy", s.fy);
  s.cx = r.number("cx", 0.5 * (s.width - 1));
  s.cy = r.number("cy", 0.5 * (s.height - 1));
  s.rate_hz = r.number("rate_hz", s.rate_hz);
  s.noise = r.boolean("noise", s.noise);
  r.require(s.width > 0 && s.width <= kMaxImageWidth, "width",
            "must be in 1.." + std::to_string(kMaxImageWidth));
  r.require(s.height > 0 && s.height <= kMaxImageHeight, "height",
            "must be in 1.." + std::to_string(kMaxImageHeight));
  r.require(s.fx > 0.0, "fx", "must be > 0");
  r.require(s.fy > 0.0, "fy", "must be > 0");
  r.require(s.rate_hz > 0.0, "rate_hz", "must be > 0");
  r.finish();
}

void read_estimator(MapReader r, EstimatorParams& e) {
  e.sigma_p_m = r.number("sigma_p_m", e.sigma_p_m);
  e.sigma_v_mps = r.number("sigma_v_mps", e.sigma_v_mps);
  e.sigma_angle_deg = r.number("sigma_angle_deg", e.sigma_angle_deg);
  e.correlation_time_s = r.number("correlation_time_s", e.correlation_time_s);
  r.require(e.sigma_p_m >= 0.0, "sigma_p_m", "must be >= 0");
  r.require(e.sigma_v_mps >= 0.0, "sigma_v_mps", "must be >= 0");
  r.require(e.sigma_angle_deg >= 0.0, "sigma_angle_deg", "must be >= 0");
  r.require(e.correlation_time_s >= 0.0, "correlation_time_s", "must be >= 0");
  r.finish();
}

void read_disturbance(MapReader r, GustParams& g) {
  g.accel_sigma_mps2 = r.scalar_or_vec3("accel_sigma_mps2", g.accel_sigma_mps2);
  g.correlation_time_s = r.number("correlation_time_s", g.correlation_time_s);
  r.require((g.accel_sigma_mps2.array() >= 0.0).all(), "accel_sigma_mps2", "must be >= 0");
  r.require(g.correlation_time_s >= 0.0, "correlation_time_s", "must be >= 0");
  r.finish();
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  MapReader root(params::load_yaml_file(path), path, "");
  Scenario s;
  s.source_file = path;
  s.name = root.text("name");
  s.duration_s = root.number("duration_s");
  root.require(s.duration_s > 0.0, "duration_s", "must be > 0");
  read_world(root.map("world"), s);
  if (root.has("geofence")) read_geofence(root.map("geofence"), s);
  read_mav(root.map("mav"), s);
  for (MapReader& r : root.map_list("static_obstacles")) s.static_obstacles.push_back(read_static(r));
  for (MapReader& r : root.map_list("walkers")) s.walkers.push_back(read_walker(r));
  read_sensor(root.map_or_empty("sensor"), s.sensor);
  read_estimator(root.map_or_empty("estimator"), s.estimator);
  read_disturbance(root.map_or_empty("disturbance"), s.disturbance);
  root.finish();
  return s;
}

}  // namespace dodge::world
