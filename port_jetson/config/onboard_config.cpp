#include "onboard_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>

#include "dodge/params/pipeline_params_yaml.hpp"
#include "dodge/params/yaml_reader.hpp"

namespace dodge::onboard {
namespace {

std::uint16_t port_value(params::MapReader& m, const std::string& key, std::uint16_t fallback,
                         bool zero_ok) {
  const int v = m.integer(key, fallback);
  m.require(v >= (zero_ok ? 0 : 1) && v <= 65535, key, "expected a port number (1..65535)");
  return static_cast<std::uint16_t>(v);
}

double positive(params::MapReader& m, const std::string& key, double fallback) {
  const double v = m.number(key, fallback);
  m.require(v > 0.0, key, "expected a positive number");
  return v;
}

FlightEnvelope read_flight_envelope(params::MapReader m) {
  FlightEnvelope e;
  e.floor_clearance_m = m.number("floor_clearance_m", e.floor_clearance_m);
  e.max_altitude_m = m.number("max_altitude_m", e.max_altitude_m);
  m.require(e.max_altitude_m > e.floor_clearance_m, "max_altitude_m",
            "must be above floor_clearance_m");
  if (m.has("geofence")) {
    params::MapReader g = m.map("geofence");
    e.has_geofence = true;
    e.geofence_min_w = g.vec3("min");
    e.geofence_max_w = g.vec3("max");
    g.require((e.geofence_max_w.array() > e.geofence_min_w.array()).all(), "max",
              "must be greater than min on every axis");
    g.finish();
    m.require(std::max(e.floor_clearance_m, e.geofence_min_w.z()) <
                  std::min(e.max_altitude_m, e.geofence_max_w.z()),
              "geofence", "leaves no altitude between floor_clearance_m and max_altitude_m");
  }
  m.finish();
  return e;
}

}  // namespace

plan::WorkspaceBox workspace_for(const FlightEnvelope& e) {
  plan::WorkspaceBox box;  // x and y: no side
  box.min_w.z() = e.floor_clearance_m;
  box.max_w.z() = e.max_altitude_m;
  if (e.has_geofence) {
    box.min_w = box.min_w.cwiseMax(e.geofence_min_w);
    box.max_w = box.max_w.cwiseMin(e.geofence_max_w);
  }
  return box;
}

bool read_onboard_config(const std::string& path, OnboardConfig& out, std::string& error) {
  try {
    const YAML::Node root = params::load_yaml_file(path);
    params::MapReader top(root, path, "");
    params::MapReader m = top.map_or_empty("onboard");
    OnboardConfig c;
    c.drone_address = m.text("drone_address", c.drone_address);
    c.discovery_port = port_value(m, "discovery_port", c.discovery_port, false);
    c.d2c_port = port_value(m, "d2c_port", c.d2c_port, true);
    c.link_bind = m.text("link_bind", c.link_bind);
    c.pose_bind = m.text("pose_bind", c.pose_bind);
    c.pose_port = port_value(m, "pose_port", c.pose_port, true);
    c.pose_max_age_s = positive(m, "pose_max_age_s", c.pose_max_age_s);
    c.log_path = m.text("log_path", c.log_path);
    c.log_depth_every = m.integer("log_depth_every", c.log_depth_every);
    m.require(c.log_depth_every >= 0, "log_depth_every", "expected 0 (no depth) or more");
    c.camera_cpu = m.integer("camera_cpu", c.camera_cpu);
    c.control_cpu = m.integer("control_cpu", c.control_cpu);
    c.min_battery_percent = m.integer("min_battery_percent", c.min_battery_percent);
    m.require(c.min_battery_percent >= 0 && c.min_battery_percent <= 100, "min_battery_percent",
              "expected a percentage");
    c.settings_timeout_s = positive(m, "settings_timeout_s", c.settings_timeout_s);
    c.inputs_timeout_s = positive(m, "inputs_timeout_s", c.inputs_timeout_s);
    c.take_off_timeout_s = positive(m, "take_off_timeout_s", c.take_off_timeout_s);
    c.land_timeout_s = positive(m, "land_timeout_s", c.land_timeout_s);
    c.safety.hover_depth_age_s = positive(m, "hover_depth_age_s", c.safety.hover_depth_age_s);
    c.safety.hover_pose_age_s = positive(m, "hover_pose_age_s", c.safety.hover_pose_age_s);
    c.safety.land_input_age_s = positive(m, "land_input_age_s", c.safety.land_input_age_s);
    m.require(c.safety.land_input_age_s > c.safety.hover_depth_age_s &&
                  c.safety.land_input_age_s > c.safety.hover_pose_age_s,
              "land_input_age_s", "must be longer than the hover thresholds");
    m.finish();
    out = c;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  return true;
}

bool read_pipeline_sections(const std::string& path, PipelineParams& out, std::string& error) {
  try {
    PipelineParams p = params::read_pipeline_params(path, {"onboard", "flight_envelope"});
    params::MapReader top(params::load_yaml_file(path), path, "");
    if (top.has("flight_envelope")) {
      const bool workspace_too = top.has("mpc") && top.map("mpc").has("workspace");
      top.require(!workspace_too, "flight_envelope",
                  "mpc.workspace is set too: the envelope is the workspace, set one of them");
      p.mpc.workspace = workspace_for(read_flight_envelope(top.map("flight_envelope")));
      if (!ok(plan::validate(p.mpc))) top.fail("flight_envelope", "rejected by the MPC's validate()");
    }
    out = p;
  } catch (const std::exception& e) {
    error = e.what();
    return false;
  }
  return true;
}

bool parse_goal(const std::string& text, Vec3& out) {
  Vec3 g;
  const char* p = text.c_str();
  for (int i = 0; i < 3; ++i) {
    char* end = nullptr;
    g[i] = std::strtod(p, &end);
    if (end == p || !std::isfinite(g[i])) return false;
    p = end;
    if (i < 2) {
      if (*p != ',') return false;
      ++p;
    }
  }
  if (*p != '\0') return false;
  out = g;
  return true;
}

}  // namespace dodge::onboard
