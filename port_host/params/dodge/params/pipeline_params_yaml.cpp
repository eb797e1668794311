#include "dodge/params/pipeline_params_yaml.hpp"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "dodge/params/yaml_reader.hpp"

namespace dodge::params {
namespace {

// One list of fields per struct, walked by a reader and by a writer (the visitor), so reading
// and writing can never disagree about names.
template <class V> void visit(V& v, DetectorParams& p) {
  v("near_m", p.near_m);
  v("far_m", p.far_m);
  v("bin_size_m", p.bin_size_m);
  v("bin_growth_per_m", p.bin_growth_per_m);
  v("column_group", p.column_group);
  v("obstacle_height_threshold_m", p.obstacle_height_threshold_m);
  v("poi_max_column_fraction", p.poi_max_column_fraction);
  v("candidate_fraction", p.candidate_fraction);
  v("bin_gap", p.bin_gap);
  v("ground_removal", p.ground_removal);
  v("ground_z_w", p.ground_z_w);
  v("ground_clearance_m", p.ground_clearance_m);
  v("min_width_m", p.min_width_m);
  v("min_pixels", p.min_pixels);
  v("front_quantile", p.front_quantile);
  v("back_quantile", p.back_quantile);
  v("row_fill_fraction", p.row_fill_fraction);
  v("min_row_pixels", p.min_row_pixels);
  v("row_gap_px", p.row_gap_px);
  v("border_margin_px", p.border_margin_px);
  v("structure_min_width_m", p.structure_min_width_m);
  v("structure_min_height_m", p.structure_min_height_m);
  v("structure_min_thickness_m", p.structure_min_thickness_m);
  v("stereo_baseline_m", p.stereo_baseline_m);
  v("stereo_subpixel", p.stereo_subpixel);
  v("depth_sigma_gain", p.depth_sigma_gain);
  v("depth_sigma_floor_m", p.depth_sigma_floor_m);
  v("pixel_sigma_px", p.pixel_sigma_px);
  v("lateral_sigma_floor_m", p.lateral_sigma_floor_m);
  v("size_sigma_floor_m", p.size_sigma_floor_m);
  v("size_sigma_gain", p.size_sigma_gain);
  v("size_pixel_sigma_px", p.size_pixel_sigma_px);
  v("cut_position_sigma_m", p.cut_position_sigma_m);
}

template <class V> void visit(V& v, TrackerParams& p) {
  v("sigma_accel_xy_mps2", p.sigma_accel_xy_mps2);
  v("sigma_accel_z_mps2", p.sigma_accel_z_mps2);
  v("sigma_size_rate_mps", p.sigma_size_rate_mps);
  v("coast_sigma_accel_xy_mps2", p.coast_sigma_accel_xy_mps2);
  v("manoeuvre_sigma_accel_xy_mps2", p.manoeuvre_sigma_accel_xy_mps2);
  v("manoeuvre_nis_on", p.manoeuvre_nis_on);
  v("manoeuvre_nis_off", p.manoeuvre_nis_off);
  v("manoeuvre_nis_time_s", p.manoeuvre_nis_time_s);
  v("manoeuvre_sigma_v_mps", p.manoeuvre_sigma_v_mps);
  v("initial_sigma_v_xy_mps", p.initial_sigma_v_xy_mps);
  v("initial_sigma_v_z_mps", p.initial_sigma_v_z_mps);
  v("gate_chi2", p.gate_chi2);
  v("cut_box_size_sigma_m", p.cut_box_size_sigma_m);
  v("cut_box_nominal_width_m", p.cut_box_nominal_width_m);
  v("cut_box_shift_min_depth_m", p.cut_box_shift_min_depth_m);
  v("cut_box_shift_centre", p.cut_box_shift_centre);
  v("side_cut_inner_edge", p.side_cut_inner_edge);
  v("cut_birth_width_m", p.cut_birth_width_m);
  v("cut_birth_height_m", p.cut_birth_height_m);
  v("far_cut_model", p.far_cut_model);
  v("cut_birth_thickness_m", p.cut_birth_thickness_m);
  v("far_cut_range_sigma_m", p.far_cut_range_sigma_m);
  v("far_cut_vertical_sigma_m", p.far_cut_vertical_sigma_m);
  v("confirm_hits", p.confirm_hits);
  v("confirm_window", p.confirm_window);
  v("max_coast_s", p.max_coast_s);
  v("max_coast_near_s", p.max_coast_near_s);
  v("coast_near_range_m", p.coast_near_range_m);
  v("reacquire_hits", p.reacquire_hits);
  v("max_coast_in_fov_s", p.max_coast_in_fov_s);
  v("fov_max_range_m", p.fov_max_range_m);
  v("fov_min_range_m", p.fov_min_range_m);
  v("fov_margin_px", p.fov_margin_px);
  v("dynamic_speed_on_mps", p.dynamic_speed_on_mps);
  v("dynamic_speed_off_mps", p.dynamic_speed_off_mps);
  v("max_sigma_v_mps", p.max_sigma_v_mps);
  v.choice("prediction_covariance", p.prediction_covariance,
           {{"paper_eq8", PredictionCovariance::PaperEq8},
            {"exact_kalman", PredictionCovariance::ExactKalman}});
  v("min_size_m", p.min_size_m);
  v("num_relevant", p.num_relevant);
}

template <class V> void visit(V& v, StaticMapParams& p) {
  v("enabled", p.enabled);
  v("cell_size_m", p.cell_size_m);
  v("window_side_cells", p.window_side_cells);
  v("min_hits", p.min_hits);
  v("min_hit_fraction", p.min_hit_fraction);
  v("keep_time_s", p.keep_time_s);
  v("clear_margin_m", p.clear_margin_m);
  v("min_return_pixels", p.min_return_pixels);
  v("track_min_static_age_s", p.track_min_static_age_s);
  v("slab_height_m", p.slab_height_m);
  v("slab_floor_m", p.slab_floor_m);
  v("min_slab_pixels", p.min_slab_pixels);
  v("point_extent_m", p.point_extent_m);
  v("surface_run_m", p.surface_run_m);
  v("extent_memory_frames", p.extent_memory_frames);
  v("query_radius_m", p.query_radius_m);
}

template <class V> void visit(V& v, RouteParams& p) {
  v("enabled", p.enabled);
  v("window_side_cells", p.window_side_cells);
  v("blocked_clearance_m", p.blocked_clearance_m);
  v("blocked_cost", p.blocked_cost);
  v("proximity_m", p.proximity_m);
  v("proximity_cost", p.proximity_cost);
  v("height_band_m", p.height_band_m);
  v("lookahead_m", p.lookahead_m);
  v("hysteresis", p.hysteresis);
}

template <class V> void visit(V& v, plan::MpcWeights& w) {
  v("goal_terminal", w.goal_terminal);
  v("goal_stage", w.goal_stage);
  v("velocity_terminal", w.velocity_terminal);
  v("input_tilt", w.input_tilt);
  v("input_vz", w.input_vz);
  v("input_yaw_rate", w.input_yaw_rate);
  v("rate_tilt", w.rate_tilt);
  v("rate_vz", w.rate_vz);
  v("rate_yaw_rate", w.rate_yaw_rate);
  v("yaw", w.yaw);
  v("collision", w.collision);
  v("collision_lambda", w.collision_lambda);
  v("collision_margin_m", w.collision_margin_m);
  v("collision_potential_ellipsoid", w.collision_potential_ellipsoid);
  v("slack_l1", w.slack_l1);
  v("slack_quadratic", w.slack_quadratic);
}

template <class V> void visit(V& v, plan::FovParams& f) {
  v("enabled", f.enabled);
  v("half_angle_horizontal_rad", f.half_angle_horizontal_rad);
  v("half_angle_vertical_rad", f.half_angle_vertical_rad);
  v("range_m", f.range_m);
  v("free_radius_m", f.free_radius_m);
}

template <class V> void visit(V& v, BebopLimits& l) {
  v("max_tilt_rad", l.max_tilt_rad);
  v("max_vz_cmd_mps", l.max_vz_cmd_mps);
  v("max_yaw_rate_rad_s", l.max_yaw_rate_rad_s);
  v("max_vxy_mps", l.max_vxy_mps);
  v("max_vz_mps", l.max_vz_mps);
}

template <class V> void visit(V& v, BebopModelParams& m) {
  v("gravity", m.gravity);
  v("k_drag_x", m.k_drag_x);
  v("k_drag_y", m.k_drag_y);
  v("k_vz", m.k_vz);
  v("tau_vz", m.tau_vz);
  v("k_phi", m.k_phi);
  v("tau_phi", m.tau_phi);
  v("k_theta", m.k_theta);
  v("tau_theta", m.tau_theta);
}

template <class V> void visit(V& v, plan::WorkspaceBox& w) {
  v("min_w", w.min_w);
  v("max_w", w.max_w);
}

template <class V> void visit(V& v, plan::BrakingParams& b) {
  v("enabled", b.enabled);
  v("deceleration_fraction", b.deceleration_fraction);
  v("reaction_time_s", b.reaction_time_s);
  v("margin_m", b.margin_m);
  v("gate_miss_q", b.gate_miss_q);
  v("dynamic_only", b.dynamic_only);
  v("skip_coasting", b.skip_coasting);
}

template <class V> void visit(V& v, plan::StaticObstacleParams& s) {
  v("enabled", s.enabled);
  v("faces_per_stage", s.faces_per_stage);
  v("margin_m", s.margin_m);
  v("search_radius_m", s.search_radius_m);
  v("position_uncertainty", s.position_uncertainty);
  v("slack_l1", s.slack_l1);
  v("slack_quadratic", s.slack_quadratic);
}

template <class V> void visit(V& v, plan::MpcParams& p) {
  v("num_stages", p.num_stages);
  v("dt_s", p.dt_s);
  v("rk4_substeps", p.rk4_substeps);
  v("mav_radius_m", p.mav_radius_m);
  v("collision_probability", p.collision_probability);
  v("process_noise_p_m", p.process_noise_p_m);
  v("process_noise_v_mps", p.process_noise_v_mps);
  v("process_noise_att_rad", p.process_noise_att_rad);
  v("yaw_reference_min_speed_mps", p.yaw_reference_min_speed_mps);
  v("yaw_reference_min_goal_distance_m", p.yaw_reference_min_goal_distance_m);
  v("yaw_reference_hold_goal_distance_m", p.yaw_reference_hold_goal_distance_m);
  v("yaw_look_at_max_offset_rad", p.yaw_look_at_max_offset_rad);
  v("yaw_look_at_near_m", p.yaw_look_at_near_m);
  v("yaw_look_at_far_m", p.yaw_look_at_far_m);
  v("max_sqp_iterations", p.max_sqp_iterations);
  v("sqp_step_tolerance", p.sqp_step_tolerance);
  v("sqp_line_search", p.sqp_line_search);
  v("qp_max_iterations", p.qp_max_iterations);
  v.section("weights", p.weights);
  v.section("fov", p.fov);
  v.section("braking", p.braking);
  v.section("static_obstacles", p.static_obstacles);
  v.section("limits", p.limits);
  v.section("model", p.model);
  v.section("workspace", p.workspace);
}

struct CameraSection {
  CameraIntrinsics* k;
  int* width;
  int* height;
};
template <class V> void visit(V& v, CameraSection& c) {
  v("fx", c.k->fx);
  v("fy", c.k->fy);
  v("cx", c.k->cx);
  v("cy", c.k->cy);
  v("width", *c.width);
  v("height", *c.height);
}

class Reader {
 public:
  explicit Reader(MapReader r) : r_(std::move(r)) {}
  void operator()(const char* key, double& x) { x = r_.number(key, x); }
  void operator()(const char* key, int& x) { x = r_.integer(key, x); }
  void operator()(const char* key, bool& x) { x = r_.boolean(key, x); }
  void operator()(const char* key, Vec3& x) { x = r_.vec3(key, x); }
  template <class E>
  void choice(const char* key, E& x, std::initializer_list<std::pair<const char*, E>> names) {
    std::string current;
    for (const auto& [name, value] : names)
      if (value == x) current = name;
    const std::string given = r_.text(key, current);
    std::string allowed;
    for (const auto& [name, value] : names) {
      if (given == name) {
        x = value;
        return;
      }
      allowed += (allowed.empty() ? "" : ", ") + std::string(name);
    }
    r_.fail(key, "expected one of " + allowed + ", got '" + given + "'");
  }
  template <class S> void section(const char* key, S& s) {
    Reader sub(r_.map_or_empty(key));
    visit(sub, s);
    sub.r_.finish();
  }
  MapReader& map() { return r_; }

 private:
  MapReader r_;
};

class Writer {
 public:
  Writer(std::ostream& out, int indent) : out_(out), pad_(static_cast<std::size_t>(indent), ' ') {}
  void operator()(const char* key, double x) { out_ << pad_ << key << ": " << number(x) << "\n"; }
  void operator()(const char* key, int x) { out_ << pad_ << key << ": " << x << "\n"; }
  void operator()(const char* key, bool x) { out_ << pad_ << key << ": " << (x ? "true" : "false") << "\n"; }
  void operator()(const char* key, const Vec3& x) {
    out_ << pad_ << key << ": [" << number(x.x()) << ", " << number(x.y()) << ", " << number(x.z()) << "]\n";
  }
  template <class E>
  void choice(const char* key, E x, std::initializer_list<std::pair<const char*, E>> names) {
    for (const auto& [name, value] : names)
      if (value == x) out_ << pad_ << key << ": " << name << "\n";
  }
  template <class S> void section(const char* key, S& s) {
    out_ << pad_ << key << ":\n";
    Writer sub(out_, static_cast<int>(pad_.size()) + 2);
    visit(sub, s);
  }

 private:
  // Shortest text that reads back to the same double; YAML spells infinity .inf.
  static std::string number(double v) {
    if (v == std::numeric_limits<double>::infinity()) return ".inf";
    if (v == -std::numeric_limits<double>::infinity()) return "-.inf";
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, res.ptr);
    // "1e-08" is a string to YAML 1.1 readers without a dot; "1.0e-08" is a number to all.
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    else if (s.find('.') == std::string::npos) s.insert(s.find('e'), ".0");
    return s;
  }
  std::ostream& out_;
  std::string pad_;
};

void check(Status status, const MapReader& root, const char* section) {
  if (!ok(status))
    root.fail(section, std::string("rejected by the component's validate() (") + to_string(status) +
                           "): a value is out of its documented range");
}

}  // namespace

PipelineParams read_pipeline_params(const std::string& path,
                                    const std::vector<std::string>& other_sections) {
  Reader root(MapReader(load_yaml_file(path), path, ""));
  for (const std::string& key : other_sections) root.map().skip(key);
  PipelineParams p;
  root.section("detector", p.detector);
  root.section("tracker", p.tracker);
  root.section("map", p.map);
  root.section("route", p.route);
  root.section("mpc", p.mpc);
  CameraSection camera{&p.intrinsics, &p.image_width, &p.image_height};
  root.section("camera", camera);
  root.map().finish();
  check(validate(p.detector), root.map(), "detector");
  check(validate(p.tracker), root.map(), "tracker");
  check(validate(p.map), root.map(), "map");
  check(validate(p.route), root.map(), "route");
  check(plan::validate(p.mpc), root.map(), "mpc");
  check(validate(p), root.map(), "camera");
  return p;
}

void write_pipeline_params(const std::string& path, const PipelineParams& params) {
  PipelineParams p = params;
  std::ostringstream text;
  text << "# dodge pipeline parameters: every field of DetectorParams, TrackerParams,\n"
          "# StaticMapParams, RouteParams, MpcParams and the camera; absent keys take the defaults documented\n"
          "# in core/dodge/*/*params*.hpp\n";
  Writer w(text, 0);
  w.section("detector", p.detector);
  w.section("tracker", p.tracker);
  w.section("map", p.map);
  w.section("route", p.route);
  w.section("mpc", p.mpc);
  CameraSection camera{&p.intrinsics, &p.image_width, &p.image_height};
  w.section("camera", camera);
  // Written under a temporary name and renamed: never a half-written parameters file.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial);
    out << text.str();
    if (!out.flush()) throw std::runtime_error(path + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw std::runtime_error(path + ": cannot rename into place: " + ec.message());
}

}  // namespace dodge::params
