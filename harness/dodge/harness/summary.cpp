#include "dodge/harness/summary.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "dodge/port/atomic_file.hpp"
#include "dodge/port/csv_writer.hpp"

namespace dodge::harness {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double rmse(const std::vector<const std::vector<double>*>& parts) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto* p : parts)
    for (double e : *p) sum += e * e, ++n;
  return n ? std::sqrt(sum / static_cast<double>(n)) : kNaN;
}

std::vector<double> scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), [k](double x) { return x * k; });
  return out;
}

// JSON has no NaN: unknown values are null.
std::string json_number(double v) { return std::isfinite(v) ? port::format_number(v) : "null"; }

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += ' ';
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string json_vec3(const Vec3& v) {
  return "[" + json_number(v.x()) + ", " + json_number(v.y()) + ", " + json_number(v.z()) + "]";
}

std::string json_box(const Vec3& min_w, const Vec3& max_w) {
  return "{\"min\": " + json_vec3(min_w) + ", \"max\": " + json_vec3(max_w) + "}";
}

std::string json_run_line(const RunLine& r) {
  std::string with = "[";
  for (std::size_t i = 0; i < r.collided_with.size(); ++i)
    with += (i ? ", " : "") + json_string(r.collided_with[i]);
  return "{\"seed\": " + std::to_string(r.seed) + ", \"collision\": " + (r.collision ? "true" : "false") +
         ", \"collided_with\": " + with + "], \"goal_reached\": " + (r.goal_reached ? "true" : "false") +
         ", \"end_reason\": " + json_string(r.end_reason) +
         ", \"min_separation_m\": " + json_number(r.min_separation_m) +
         ", \"min_separation_time_s\": " + json_number(r.min_separation_time_s) +
         ", \"min_separation_to\": " + json_string(r.min_separation_to) +
         ", \"min_obstacle_separation_m\": " + json_number(r.min_obstacle_separation_m) + "}";
}

std::string json_percentiles(const Percentiles& p) {
  return "{\"p50\": " + json_number(p.p50) + ", \"p75\": " + json_number(p.p75) +
         ", \"p99\": " + json_number(p.p99) + ", \"max\": " + json_number(p.max) +
         ", \"count\": " + std::to_string(p.count) + "}";
}

// The static map's use by the MPC: max slack, steps that used slack, mean boxes and faces per
// step, the smallest plan margin to a static face (null: no step had faces).
std::string json_static_usage(const StaticUsage& u) {
  std::ostringstream o;
  o << "{\"steps\": " << u.steps << ", \"max_slack_m\": " << json_number(u.max_slack_m)
    << ", \"slack_steps\": " << u.slack_steps << ", \"mean_boxes\": " << json_number(u.mean_boxes())
    << ", \"mean_faces\": " << json_number(u.mean_faces()) << ", \"min_margin_m\": "
    << (u.steps_with_faces ? json_number(u.min_margin_m) : std::string("null")) << "}";
  return o.str();
}

}  // namespace

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

Percentiles percentiles(const std::vector<double>& v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  p.p50 = percentile(v, 0.50);
  p.p75 = percentile(v, 0.75);
  p.p99 = percentile(v, 0.99);
  p.max = *std::max_element(v.begin(), v.end());
  return p;
}

Summary summarise(const std::string& scenario, const std::vector<RunResult>& runs) {
  Summary s;
  s.scenario = scenario;
  s.runs = static_cast<int>(runs.size());
  s.min_separation_m = runs.empty() ? kNaN : 1e9;
  s.min_obstacle_separation_m = runs.empty() ? kNaN : 1e9;
  s.min_wall_clearance_m = runs.empty() ? kNaN : 1e9;
  std::vector<double> separations, detect, mpc;
  std::vector<const std::vector<double>*> pos_err, vel_err, coast_pos, coast_vel;
  double time_sum = 0.0, flight_s = 0.0;
  std::uint64_t plant_steps = 0, over_speed_steps = 0;
  int false_tracks = 0;
  for (const RunResult& r : runs) {
    if (r.collision) ++s.collisions;
    if (r.goal_reached) ++s.goal_reached, time_sum += r.time_to_goal_s;
    if (r.collision || !r.goal_reached) {
      std::ostringstream why;
      why << r.seed << ": ";
      if (r.collision) {
        why << "collision with";
        for (std::size_t i = 0; i < r.collided_with.size(); ++i)
          why << (i ? ", " : " ") << r.collided_with[i];
      } else {
        why << r.end_reason;
      }
      why << ", min separation " << std::fixed << std::setprecision(3) << r.min_separation_m
          << " m to " << r.min_separation_to << " at " << std::setprecision(2) << r.min_separation_time_s
          << " s";
      s.failed_runs.push_back(why.str());
    }
    if (std::find(r.collided_with.begin(), r.collided_with.end(), separation_target_name(nullptr)) !=
        r.collided_with.end())
      ++s.wall_collisions;
    s.run_lines.push_back(RunLine{r.seed, r.collision, r.goal_reached, r.end_reason, r.min_separation_m,
                                  r.min_separation_time_s, r.min_separation_to,
                                  r.min_obstacle_separation_m, r.collided_with});
    s.min_separation_m = std::min(s.min_separation_m, r.min_separation_m);
    s.min_obstacle_separation_m = std::min(s.min_obstacle_separation_m, r.min_obstacle_separation_m);
    s.min_wall_clearance_m = std::min(s.min_wall_clearance_m, r.min_wall_clearance_m);
    s.max_speed_mps = std::max(s.max_speed_mps, r.max_speed_mps);
    plant_steps += r.plant_steps;
    over_speed_steps += r.over_speed_limit_steps;
    s.relaxed_state_row_steps += r.relaxed_state_row_steps;
    s.free_response_relaxation_steps += r.free_response_relaxation_steps;
    s.static_usage.merge(r.static_usage);
    separations.insert(separations.end(), r.separation_samples_m.begin(), r.separation_samples_m.end());
    pos_err.push_back(&r.track_pos_err_m);
    vel_err.push_back(&r.track_vel_err_mps);
    coast_pos.push_back(&r.coast_pos_err_m);
    coast_vel.push_back(&r.coast_vel_err_mps);
    s.track_samples += r.track_pos_err_m.size();
    s.coast_samples += r.coast_pos_err_m.size();
    for (int id : r.false_track_ids)
      if (!r.true_track_ids.count(id)) ++false_tracks;
    flight_s += r.end_time_s;
    const std::vector<double> d = scaled(r.detect_us, 1e-3), m = scaled(r.mpc_us, 1e-3);
    detect.insert(detect.end(), d.begin(), d.end());
    mpc.insert(mpc.end(), m.begin(), m.end());
    for (const auto& [status, n] : r.mpc_status) s.mpc_status[status] += n;
  }
  for (const char* key : {"ok", "max_iterations", "infeasible", "fallback"}) s.mpc_status[key] += 0;
  s.separation_p5_m = separations.empty() ? kNaN : percentile(separations, 0.05);
  s.over_speed_limit_fraction =
      plant_steps ? static_cast<double>(over_speed_steps) / static_cast<double>(plant_steps) : 0.0;
  s.mean_time_to_goal_s = s.goal_reached ? time_sum / s.goal_reached : kNaN;
  s.track_pos_rmse_m = rmse(pos_err);
  s.track_vel_rmse_mps = rmse(vel_err);
  s.coast_pos_rmse_m = rmse(coast_pos);
  s.coast_vel_rmse_mps = rmse(coast_vel);
  s.false_tracks_per_min = flight_s > 0.0 ? false_tracks / (flight_s / 60.0) : 0.0;
  s.detect_ms = percentiles(detect);
  s.mpc_ms = percentiles(mpc);
  return s;
}

void write_summary_json(const std::string& path, const Summary& s) {
  port::AtomicFile f(path);
  std::ostream& o = f.stream();
  o << "{\n  \"scenario\": " << json_string(s.scenario) << ",\n  \"mav_radius_m\": " << json_number(s.mav_radius_m) << ",\n  \"runs\": " << s.runs
    << ",\n  \"known_workspace\": " << (s.known_workspace ? "true" : "false")
    << ",\n  \"room\": " << json_box(s.room_min_w, s.room_max_w)
    << ",\n  \"geofence\": " << (s.has_geofence ? json_box(s.geofence_min_w, s.geofence_max_w) : "null")
    << ",\n  \"collisions\": " << s.collisions << ",\n  \"wall_collisions\": " << s.wall_collisions
    << ",\n  \"goal_reached\": " << s.goal_reached
    << ",\n  \"min_separation_m\": " << json_number(s.min_separation_m)
    << ",\n  \"min_obstacle_separation_m\": " << json_number(s.min_obstacle_separation_m)
    << ",\n  \"separation_p5_m\": " << json_number(s.separation_p5_m)
    << ",\n  \"mean_time_to_goal_s\": " << json_number(s.mean_time_to_goal_s)
    << ",\n  \"max_speed_mps\": " << json_number(s.max_speed_mps)
    << ",\n  \"over_speed_limit_fraction\": " << json_number(s.over_speed_limit_fraction)
    << ",\n  \"track_pos_rmse_m\": " << json_number(s.track_pos_rmse_m)
    << ",\n  \"track_vel_rmse_mps\": " << json_number(s.track_vel_rmse_mps)
    << ",\n  \"track_samples\": " << s.track_samples
    << ",\n  \"coast_pos_rmse_m\": " << json_number(s.coast_pos_rmse_m)
    << ",\n  \"coast_vel_rmse_mps\": " << json_number(s.coast_vel_rmse_mps)
    << ",\n  \"coast_samples\": " << s.coast_samples
    << ",\n  \"false_tracks_per_min\": " << json_number(s.false_tracks_per_min)
    << ",\n  \"detect_ms\": " << json_percentiles(s.detect_ms)
    << ",\n  \"mpc_ms\": " << json_percentiles(s.mpc_ms) << ",\n  \"mpc_status\": {";
  bool first = true;
  for (const auto& [k, n] : s.mpc_status) {
    o << (first ? "" : ", ") << json_string(k) << ": " << n;
    first = false;
  }
  o << "},\n  \"relaxed_state_row_steps\": " << s.relaxed_state_row_steps
    << ",\n  \"free_response_relaxation_steps\": " << s.free_response_relaxation_steps
    << ",\n  \"static\": " << json_static_usage(s.static_usage)
    << ",\n  \"min_wall_clearance_m\": " << json_number(s.min_wall_clearance_m)
    << ",\n  \"real_time_factor\": " << json_number(s.real_time_factor)
    << ",\n  \"failed_runs\": [";
  for (std::size_t i = 0; i < s.failed_runs.size(); ++i)
    o << (i ? ", " : "") << json_string(s.failed_runs[i]);
  o << "],\n  \"per_run\": [";
  for (std::size_t i = 0; i < s.run_lines.size(); ++i)
    o << (i ? ",\n    " : "\n    ") << json_run_line(s.run_lines[i]);
  o << (s.run_lines.empty() ? "" : "\n  ") << "]\n}\n";
  f.commit();
}

std::string format_summary_table(const Summary& s) {
  std::ostringstream o;
  const auto row = [&](const std::string& name, const std::string& value) {
    o << "  " << std::left << std::setw(32) << name << value << "\n";
  };
  const auto num = [](double v, int digits) {
    if (!std::isfinite(v)) return std::string("n/a");
    std::ostringstream x;
    x << std::fixed << std::setprecision(digits) << v;
    return x.str();
  };
  const auto pct = [&](const Percentiles& p) {
    return num(p.p50, 2) + " / " + num(p.p75, 2) + " / " + num(p.p99, 2) + " / " + num(p.max, 2);
  };
  o << "scenario " << s.scenario << ": " << s.runs << " runs ("
    << (s.known_workspace ? "walls known to the planner" : "walls unknown: flight envelope only") << ")\n";
  row("collisions", std::to_string(s.collisions) + " runs (" + std::to_string(s.wall_collisions) +
                        " with a wall)");
  row("goal reached", std::to_string(s.goal_reached) + " runs (" +
                          num(s.runs ? 100.0 * s.goal_reached / s.runs : 0.0, 1) + " %)");
  row("min separation", num(s.min_separation_m, 3) + " m (obstacles only " +
                            num(s.min_obstacle_separation_m, 3) + " m)");
  row("separation p5", num(s.separation_p5_m, 3) + " m");
  row("mean time to goal", num(s.mean_time_to_goal_s, 2) + " s");
  row("max speed", num(s.max_speed_mps, 2) + " m/s (" + num(100.0 * s.over_speed_limit_fraction, 2) +
                       " % of the time over 1.05 x the limit)");
  row("track position RMSE", num(s.track_pos_rmse_m, 3) + " m (updated tracks, " +
                                 std::to_string(s.track_samples) + " samples)");
  row("track velocity RMSE", num(s.track_vel_rmse_mps, 3) + " m/s");
  row("coasting track position RMSE", num(s.coast_pos_rmse_m, 3) + " m (" +
                                          std::to_string(s.coast_samples) + " samples)");
  row("coasting track velocity RMSE", num(s.coast_vel_rmse_mps, 3) + " m/s");
  row("false tracks", num(s.false_tracks_per_min, 2) + " per min");
  row("detect+track ms p50/75/99/max", pct(s.detect_ms));
  row("mpc ms p50/75/99/max", pct(s.mpc_ms));
  std::string statuses;
  for (const auto& [k, n] : s.mpc_status) statuses += (statuses.empty() ? "" : ", ") + k + " " + std::to_string(n);
  row("mpc status", statuses);
  row("steps with state rows widened", std::to_string(s.relaxed_state_row_steps) + " (" +
                                           std::to_string(s.free_response_relaxation_steps) +
                                           " to the free response)");
  const StaticUsage& st = s.static_usage;
  row("static boxes / faces per step", num(st.mean_boxes(), 1) + " / " + num(st.mean_faces(), 1) +
                                           " (mean over " + std::to_string(st.steps) + " steps)");
  row("static slack", "max " + num(st.max_slack_m, 4) + " m, " + std::to_string(st.slack_steps) +
                          " steps > 1e-6 m; min margin " +
                          (st.steps_with_faces ? num(st.min_margin_m, 3) + " m" : std::string("n/a")));
  row("min wall clearance", num(s.min_wall_clearance_m, 3) + " m");
  for (const std::string& f : s.failed_runs) row("failed run", f);
  return o.str();
}

}  // namespace dodge::harness
