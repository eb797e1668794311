#include "dodge/harness/run_logs.hpp"

#include <filesystem>

namespace dodge::harness {
namespace {

using port::format_number;

std::string in(const std::string& dir, const char* name) {
  return (std::filesystem::path(dir) / name).string();
}

}  // namespace

PerceptionLogs::PerceptionLogs(const std::string& dir)
    : detections_(in(dir, "detections.csv"),
                  {"t_s", "frame", "px", "py", "pz", "l", "w", "h", "yaw", "structure",
                   "u_left", "u_right", "v_top", "v_bottom", "depth_m", "pixels"}),
      tracks_(in(dir, "tracks.csv"),
              {"t_s", "frame", "id", "confirmed", "px", "py", "pz", "vx", "vy", "vz", "l", "w", "h",
               "static", "status", "sigma_px", "sigma_py", "sigma_vx", "sigma_vy"}) {}

void PerceptionLogs::detections(double t_s, long frame, const DetectionList& list) {
  for (const Detection& d : list)
    detections_.row({t_s, static_cast<double>(frame), d.p_w.x(), d.p_w.y(), d.p_w.z(), d.size_w.x(),
                     d.size_w.y(), d.size_w.z(), d.yaw_w, d.structure ? 1.0 : 0.0,
                     static_cast<double>(d.u_left), static_cast<double>(d.u_right),
                     static_cast<double>(d.v_top), static_cast<double>(d.v_bottom), d.p_b.x(),
                     static_cast<double>(d.pixel_count)});
}

void PerceptionLogs::tracks(double t_s, long frame, const TrackList& list) {
  for (const Track& tr : list) {
    const Vec3 p = tr.p_w(), v = tr.v_w(), s = tr.size();
    tracks_.row_text({format_number(t_s), std::to_string(frame), std::to_string(tr.id),
                      tr.confirmed() ? "1" : "0", format_number(p.x()), format_number(p.y()),
                      format_number(p.z()), format_number(v.x()), format_number(v.y()),
                      format_number(v.z()), format_number(s.x()), format_number(s.y()),
                      format_number(s.z()), tr.motion == MotionLabel::Static ? "1" : "0",
                      to_string(tr.status), format_number(std::sqrt(tr.P(kTrackP, kTrackP))),
                      format_number(std::sqrt(tr.P(kTrackP + 1, kTrackP + 1))),
                      format_number(std::sqrt(tr.P(kTrackV, kTrackV))),
                      format_number(std::sqrt(tr.P(kTrackV + 1, kTrackV + 1)))});
  }
}

void PerceptionLogs::commit() {
  detections_.commit();
  tracks_.commit();
}

RunLogs::RunLogs(const std::string& dir)
    : trajectory_(in(dir, "trajectory.csv"),
                  {"t_s", "px", "py", "pz", "vx", "vy", "vz", "phi", "theta", "psi", "phi_c",
                   "theta_c", "vz_c", "psi_rate_c", "nearest_separation_m"}),
      obstacles_(in(dir, "obstacles_truth.csv"),
                 {"t_s", "id", "kind", "px", "py", "pz", "vx", "vy", "vz", "ex", "ey", "ez", "yaw",
                  "separation_m"}),
      perception_(dir),
      plans_(in(dir, "plans.csv"),
             {"t_s", "outcome", "stage", "t_stage_s", "px", "py", "pz", "vx", "vy", "vz", "phi_c",
              "theta_c", "vz_c", "psi_rate_c"}),
      timing_(in(dir, "timing.csv"),
              {"t_s", "call", "duration_us", "status", "detections", "tracks", "obstacles",
               "qp_iterations", "fallback", "relaxed_state_rows", "relaxed_to_free_response",
               "static_cells", "static_boxes", "static_faces", "static_slack_m",
               "min_static_margin_m", "waypoint_x", "waypoint_y", "waypoint_z"}),
      static_map_(dir) {}

void RunLogs::trajectory(double t_s, const StateVector& x, const InputVector& u, double nearest_m) {
  trajectory_.row({t_s, x[kPx], x[kPy], x[kPz], x[kVx], x[kVy], x[kVz], x[kPhi], x[kTheta], x[kPsi],
                   u[kPhiCmd], u[kThetaCmd], u[kVzCmd], u[kPsiRateCmd], nearest_m});
}

void RunLogs::obstacles(double t_s, const std::vector<world::ObstacleState>& list, const Vec3& mav) {
  for (const world::ObstacleState& o : list)
    obstacles_.row_text({format_number(t_s), std::to_string(o.id), std::to_string(static_cast<int>(o.kind)),
                         format_number(o.center.x()), format_number(o.center.y()),
                         format_number(o.center.z()), format_number(o.velocity.x()),
                         format_number(o.velocity.y()), format_number(o.velocity.z()),
                         format_number(o.extent.x()), format_number(o.extent.y()),
                         format_number(o.extent.z()), format_number(o.yaw_rad),
                         format_number(world::World::separation(o, mav))});
}

void RunLogs::depth_call(double t_s, double us, Status status, int detections, int tracks,
                         int static_cells) {
  timing_.row_text({format_number(t_s), "depth", format_number(us), to_string(status),
                    std::to_string(detections), std::to_string(tracks), "", "", "", "", "",
                    std::to_string(static_cells), "", "", "", "", "", "", ""});
}

void RunLogs::control_call(double t_s, double us, const std::string& outcome,
                           const plan::MpcInfo& info, const Vec3& waypoint_w) {
  timing_.row_text({format_number(t_s), "mpc", format_number(us), outcome, "", "",
                    std::to_string(info.num_obstacles), std::to_string(info.qp_iterations),
                    info.fallback ? "1" : "0", std::to_string(info.relaxed_state_rows),
                    info.relaxed_to_free_response ? "1" : "0", "",
                    std::to_string(info.num_static_boxes), std::to_string(info.num_static_faces),
                    format_number(info.static_slack), format_number(info.min_static_margin),
                    format_number(waypoint_w.x()), format_number(waypoint_w.y()),
                    format_number(waypoint_w.z())});
}

void RunLogs::plan(double t_s, const std::string& outcome, const plan::MpcPlan& plan) {
  for (int k = 0; k <= plan.num_stages; ++k) {
    const StateVector& x = plan.x[k];
    const InputVector u = k < plan.num_stages ? plan.u[k] : InputVector::Zero();
    plans_.row_text({format_number(t_s), outcome, std::to_string(k),
                     format_number(plan.t0_s + k * plan.dt_s), format_number(x[kPx]),
                     format_number(x[kPy]), format_number(x[kPz]), format_number(x[kVx]),
                     format_number(x[kVy]), format_number(x[kVz]), format_number(u[0]),
                     format_number(u[1]), format_number(u[2]), format_number(u[3])});
  }
}

void RunLogs::commit(const StaticMap& final_map) {
  static_map_.finish(final_map);
  trajectory_.commit();
  obstacles_.commit();
  perception_.commit();
  plans_.commit();
  timing_.commit();
}

}  // namespace dodge::harness
