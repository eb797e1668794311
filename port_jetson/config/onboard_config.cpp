#include "onboard_config.hpp"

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

}  // namespace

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
    out = params::read_pipeline_params(path, {"onboard"});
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
