#include "golden/golden_run.hpp"

#include <stdexcept>

#include "dodge/port/csv_writer.hpp"
#include "dodge/port/depth_sequence.hpp"
#include "dodge/port/state_from_poses.hpp"

namespace dodge::golden {
namespace {

enum Table : std::size_t { kFrames, kDetections, kTracks, kPredictions, kCommands };

// One CSV row of mixed fields; numbers in the shortest text that reads back to the same bits.
class Row {
 public:
  explicit Row(std::string& out) : out_(out) {}
  ~Row() { out_ += '\n'; }
  Row& f(double v) { return text(port::format_number(v)); }
  Row& i(long v) { return text(std::to_string(v)); }
  Row& b(bool v) { return text(v ? "1" : "0"); }
  Row& text(const std::string& s) {
    if (!first_) out_ += ',';
    first_ = false;
    out_ += s;
    return *this;
  }
  Row& vec(const Vec3& v) { return f(v.x()).f(v.y()).f(v.z()); }
  Row& upper(const Mat3& m) {  // the upper triangle of a symmetric 3x3: xx xy xz yy yz zz
    return f(m(0, 0)).f(m(0, 1)).f(m(0, 2)).f(m(1, 1)).f(m(1, 2)).f(m(2, 2));
  }

 private:
  std::string& out_;
  bool first_ = true;
};

std::string header(std::initializer_list<const char*> columns) {
  std::string h;
  for (const char* c : columns) h += (h.empty() ? "" : ",") + std::string(c);
  return h + '\n';
}

}  // namespace

Recording load_recording(const std::string& dir) {
  const port::DepthSequence seq = port::DepthSequence::open(dir);
  Recording rec;
  rec.dir = dir;
  rec.camera = seq.camera();
  rec.poses = seq.poses();
  const std::size_t n = seq.frames().size();
  if (n == 0) throw std::runtime_error(dir + ": the sequence has no frames");
  rec.frames.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    rec.t_s.push_back(seq.frames()[i].t_s);
    rec.camera_poses.push_back(seq.camera_pose_of(i));
    seq.read_frame(i, rec.frames[i]);
  }
  return rec;
}

Goal default_goal(const Recording& recording) {
  const PoseEstimate first = recording.poses.at(recording.t_s.front());
  Goal goal;
  goal.p_w = first.p_w + first.q_wb * Vec3(8.0, 0.0, 0.0);
  return goal;
}

GoldenRun::GoldenRun(const Recording& recording, const Goal& goal) : rec_(recording), goal_(goal) {
  PipelineParams params;
  params.camera.set_intrinsics(rec_.camera.intrinsics);
  params.camera.width = rec_.camera.width;
  params.camera.height = rec_.camera.height;
  pipeline_ = std::make_unique<Pipeline>(params);
  if (!ok(pipeline_->init_status()))
    throw std::runtime_error(rec_.dir +
                             ": the default pipeline parameters are invalid for this camera");
  tables_[kFrames] = header({"frame", "t_s", "depth_status", "detect_status", "track_status",
                             "detections", "tracks"});
  tables_[kDetections] = header(
      {"frame", "t_s", "index", "px", "py", "pz", "l", "w", "h", "sxx", "sxy", "sxz", "syy", "syz",
       "szz", "sll", "slw", "slh", "sww", "swh", "shh", "yaw", "pbx", "pby", "pbz", "lb", "wb",
       "hb", "u_left", "u_right", "v_top", "v_bottom", "d_top_m", "d_bottom_m", "pixels",
       "border", "range_limit", "structure"});
  tables_[kTracks] = header(
      {"frame", "t_s", "id", "status", "motion", "track_t_s", "px", "py", "pz", "vx", "vy", "vz",
       "l", "w", "h", "P_px", "P_py", "P_pz", "P_vx", "P_vy", "P_vz", "P_l", "P_w", "P_h", "yaw",
       "born_t_s", "last_matched_t_s", "unmatched_s", "unmatched_in_fov_s", "hit_history",
       "hits", "frames", "consecutive_misses", "consecutive_hits", "last_d2"});
  tables_[kPredictions] = header(
      {"step", "t_s", "rank", "id", "dynamic", "coasting", "last_matched_t_s", "a", "b", "c",
       "yaw", "vx", "vy", "vz", "stage", "t_stage_s", "px", "py", "pz", "sxx", "sxy", "sxz",
       "syy", "syz", "szz"});
  tables_[kCommands] = header(
      {"step", "t_s", "status", "select_status", "phi_c", "theta_c", "vz_c", "psi_rate_c",
       "mpc_status", "qp_status", "qp_iterations", "sqp_iterations", "fallback", "fallback_kind",
       "plan_age", "obstacles", "qp_variables", "qp_rows", "objective", "step_inf_norm",
       "max_obstacle_slack", "fov_slack", "min_chance_margin", "min_fov_margin",
       "max_state_violation", "relaxed_state_rows", "relaxed_to_free_response",
       "max_braking_slack", "inside_obstacle", "x0_px", "x0_py", "x0_pz",
       "x0_vx", "x0_vy", "x0_vz", "x0_phi", "x0_theta", "x0_psi", "xN_px", "xN_py", "xN_pz"});
}

GoldenRun::~GoldenRun() = default;

bool GoldenRun::done() const {
  return next_frame_ == rec_.t_s.size() &&
         rec_.t_s.front() + next_control_ * kControlPeriodS > rec_.t_s.back() + 1e-9;
}

void GoldenRun::step() {
  const double t_control = rec_.t_s.front() + next_control_ * kControlPeriodS;
  if (next_frame_ < rec_.t_s.size() && rec_.t_s[next_frame_] <= t_control + 1e-9) {
    frame(next_frame_++);
  } else if (!done()) {
    control(next_control_++);
  }
}

void GoldenRun::run() {
  while (!done()) step();
}

void GoldenRun::frame(std::size_t i) {
  const DepthImageView view{rec_.frames[i].data(), rec_.camera.width, rec_.camera.height,
                            rec_.camera.width, rec_.t_s[i]};
  const Status status = pipeline_->on_depth(view, rec_.camera_poses[i]);
  if (status == Status::InvalidInput)
    throw std::runtime_error(rec_.dir + "/" + port::frame_file_name(static_cast<int>(i)) +
                             ": the pipeline refused the frame or its pose (invalid_input)");
  const PipelineInfo& info = pipeline_->info();
  const long frame = static_cast<long>(i);
  const double t = rec_.t_s[i];
  Row(tables_[kFrames]).i(frame).f(t).text(to_string(status)).text(to_string(info.detect_status))
      .text(to_string(info.track_status)).i(info.num_detections).i(info.num_tracks);
  long index = 0;
  for (const Detection& d : pipeline_->detections()) {
    Row(tables_[kDetections]).i(frame).f(t).i(index++).vec(d.p_w).vec(d.size_w).upper(d.sigma_p_w)
        .upper(d.sigma_s).f(d.yaw_w).vec(d.p_b).vec(d.size_b).i(d.u_left).i(d.u_right).i(d.v_top)
        .i(d.v_bottom).f(d.d_top_m).f(d.d_bottom_m).i(d.pixel_count).b(d.cut.image_border())
        .b(d.cut.range_limit()).b(d.structure);
  }
  for (const Track& tr : pipeline_->tracks()) {
    Row row(tables_[kTracks]);
    row.i(frame).f(t).i(tr.id).text(to_string(tr.status)).text(to_string(tr.motion)).f(tr.t_s);
    for (int k = 0; k < tr.x.size(); ++k) row.f(tr.x[k]);
    for (int k = 0; k < tr.x.size(); ++k) row.f(tr.P(k, k));
    row.f(tr.yaw_w).f(tr.born_t_s).f(tr.last_matched_t_s).f(tr.unmatched_s).f(tr.unmatched_in_fov_s)
        .i(static_cast<long>(tr.hit_history)).i(tr.hits).i(tr.frames).i(tr.consecutive_misses)
        .i(tr.consecutive_hits).f(tr.last_d2);
  }
}

void GoldenRun::control(long j) {
  const double t = rec_.t_s.front() + j * kControlPeriodS;
  const MavState state = port::state_from_poses(rec_.poses, t);
  InputVector u = InputVector::Zero();
  const Status status = pipeline_->on_control(t, state, goal_, &u);
  const PipelineInfo& info = pipeline_->info();
  const plan::MpcInfo& mpc = pipeline_->mpc_info();
  const plan::MpcPlan& plan = pipeline_->plan();
  long rank = 0;
  for (const PredictedObstacle& o : pipeline_->obstacles()) {
    for (int k = 0; k <= o.num_stages; ++k) {
      Row(tables_[kPredictions]).i(j).f(t).i(rank).i(o.id).b(o.dynamic).b(o.coasting)
          .f(o.last_matched_t_s).vec(o.semi_axes).f(o.yaw_w).vec(o.v_w).i(k)
          .f(o.t0_s + k * o.dt_s).vec(o.p_w[k]).upper(o.sigma_p_w[k]);
    }
    ++rank;
  }
  Row row(tables_[kCommands]);
  row.i(j).f(t).text(to_string(status)).text(to_string(info.select_status));
  for (int k = 0; k < u.size(); ++k) row.f(u[k]);
  row.text(to_string(mpc.status)).text(qp::to_string(mpc.qp_status)).i(mpc.qp_iterations)
      .i(mpc.sqp_iterations).b(mpc.fallback).text(plan::to_string(mpc.fallback_kind))
      .i(mpc.plan_age).i(mpc.num_obstacles).i(mpc.qp_variables).i(mpc.qp_rows).f(mpc.objective)
      .f(mpc.step_inf_norm).f(mpc.max_obstacle_slack).f(mpc.fov_slack).f(mpc.min_chance_margin)
      .f(mpc.min_fov_margin).f(mpc.max_state_violation).i(mpc.relaxed_state_rows)
      .b(mpc.relaxed_to_free_response).f(mpc.max_braking_slack).b(mpc.inside_obstacle);
  for (int k = 0; k < state.x.size(); ++k) row.f(state.x[k]);
  const int n = plan.num_stages;
  row.f(plan.x[n][kPx]).f(plan.x[n][kPy]).f(plan.x[n][kPz]);
}

}  // namespace dodge::golden
