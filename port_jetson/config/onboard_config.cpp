#include "onboard_config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>

#include "dodge/params/pipeline_params_yaml.hpp"
#include "dodge/params/table_reader.hpp"
#include "dodge/params/yaml_reader.hpp"

namespace dodge::onboard {
namespace {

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
    params::TableReader reader(top.map_or_empty("onboard"));
    OnboardConfig c;
    visit_params(reader, c);
    params::MapReader& m = reader.map();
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
