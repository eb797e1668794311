#include "dodge/plan/cc_mpc.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/math/erfinv.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/math/symmetric.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/discretization.hpp"
#include "dodge/plan/fallback.hpp"
#include "dodge/plan/fov.hpp"
#include "dodge/plan/merit.hpp"
#include "dodge/plan/stage_cost.hpp"
#include "dodge/plan/uncertainty.hpp"
#include "dodge/plan/yaw_reference.hpp"
#include "dodge/validate.hpp"

namespace dodge::plan {

const char* to_string(FallbackKind kind) {
  switch (kind) {
    case FallbackKind::None: return "none";
    case FallbackKind::ShiftedPlan: return "shifted_plan";
    case FallbackKind::Brake: return "brake";
  }
  return "unknown";
}

namespace {
// The statics of the overloads without them, built once rather than 14 kB per call.
const StaticBoxList kNoStaticBoxes{};

bool positive_finite(double v) { return std::isfinite(v) && v > 0.0; }
bool nonnegative_finite(double v) { return std::isfinite(v) && v >= 0.0; }

Status status_from_qp(qp::QpStatus s) {
  switch (s) {
    case qp::QpStatus::Solved: return Status::Ok;
    case qp::QpStatus::MaxIterations: return Status::MaxIterations;
    case qp::QpStatus::PrimalInfeasible: return Status::Infeasible;
    case qp::QpStatus::InvalidInput: return Status::InvalidInput;
    case qp::QpStatus::NumericalFailure: return Status::NumericalFailure;
  }
  return Status::NumericalFailure;
}
}  // namespace

Status validate(const MpcParams& p) {
  if (p.num_stages < 1 || p.num_stages > kMaxHorizon) return Status::InvalidInput;
  if (!positive_finite(p.dt_s) || p.rk4_substeps < 1 || p.rk4_substeps > 16)
    return Status::InvalidInput;
  if (!nonnegative_finite(p.mav_radius_m)) return Status::InvalidInput;
  if (!(p.collision_probability > 0.0 && p.collision_probability < 0.5))
    return Status::InvalidInput;
  const BebopLimits& l = p.limits;
  if (!positive_finite(l.max_tilt_rad) || l.max_tilt_rad > deg_to_rad(30.0) + 1e-12 ||
      !positive_finite(l.max_vz_cmd_mps) || !positive_finite(l.max_yaw_rate_rad_s) ||
      !positive_finite(l.max_vxy_mps) || !positive_finite(l.max_vz_mps))
    return Status::InvalidInput;
  const BebopModelParams& m = p.model;
  if (!positive_finite(m.gravity) || !nonnegative_finite(m.k_drag_x) ||
      !nonnegative_finite(m.k_drag_y) || !positive_finite(m.tau_vz) ||
      !positive_finite(m.tau_phi) || !positive_finite(m.tau_theta) || !std::isfinite(m.k_vz) ||
      !std::isfinite(m.k_phi) || !std::isfinite(m.k_theta))
    return Status::InvalidInput;
  for (int i = 0; i < 3; ++i)
    if (std::isnan(p.workspace.min_w[i]) || std::isnan(p.workspace.max_w[i]) ||
        !(p.workspace.min_w[i] < p.workspace.max_w[i]))
      return Status::InvalidInput;
  const FovParams& f = p.fov;
  if (!(f.half_angle_horizontal_rad > 0.0 && f.half_angle_horizontal_rad < kPi / 2) ||
      !(f.half_angle_vertical_rad > 0.0 && f.half_angle_vertical_rad < kPi / 2) ||
      !positive_finite(f.range_m) || !nonnegative_finite(f.free_radius_m))
    return Status::InvalidInput;
  const MpcWeights& w = p.weights;
  // Positive input weights keep the condensed Hessian positive definite.
  if (!positive_finite(w.input_tilt) || !positive_finite(w.input_vz) ||
      !positive_finite(w.input_yaw_rate) || !positive_finite(w.slack_quadratic))
    return Status::InvalidInput;
  const double nonneg[] = {w.goal_terminal, w.goal_stage, w.velocity_terminal, w.rate_tilt,
                           w.rate_vz, w.rate_yaw_rate, w.yaw, w.collision, w.collision_lambda,
                           w.collision_margin_m, w.slack_l1};
  for (double v : nonneg)
    if (!nonnegative_finite(v)) return Status::InvalidInput;
  if (!nonnegative_finite(p.process_noise_p_m) || !nonnegative_finite(p.process_noise_v_mps) ||
      !nonnegative_finite(p.process_noise_att_rad))
    return Status::InvalidInput;
  if (!nonnegative_finite(p.yaw_reference_min_speed_mps) ||
      !nonnegative_finite(p.yaw_reference_min_goal_distance_m) ||
      !nonnegative_finite(p.yaw_reference_hold_goal_distance_m) ||
      !(nonnegative_finite(p.yaw_look_at_max_offset_rad) &&
        p.yaw_look_at_max_offset_rad < kPi) ||
      !nonnegative_finite(p.yaw_look_at_near_m) ||
      !(std::isfinite(p.yaw_look_at_far_m) && p.yaw_look_at_far_m >= p.yaw_look_at_near_m))
    return Status::InvalidInput;
  const BrakingParams& b = p.braking;
  if (!positive_finite(b.deceleration_fraction) || !nonnegative_finite(b.reaction_time_s) ||
      !nonnegative_finite(b.margin_m) || !(std::isfinite(b.gate_miss_q) && b.gate_miss_q >= 1.0))
    return Status::InvalidInput;
  const StaticObstacleParams& st = p.static_obstacles;
  if (st.faces_per_stage < 1 || st.faces_per_stage > kMaxStaticFacesPerStage ||
      !nonnegative_finite(st.margin_m) || !positive_finite(st.search_radius_m) ||
      !nonnegative_finite(st.slack_l1) || !positive_finite(st.slack_quadratic))
    return Status::InvalidInput;
  if (p.max_sqp_iterations < 1 || !nonnegative_finite(p.sqp_step_tolerance) ||
      p.qp_max_iterations < 1)
    return Status::InvalidInput;
  return Status::Ok;
}

Status validate_obstacles(const PredictedObstacleList& obstacles, const MpcParams& params) {
  const int n = params.num_stages;
  for (const PredictedObstacle& o : obstacles) {
    if (o.num_stages < n || o.num_stages > kMaxHorizon) return Status::InvalidInput;
    if (!(std::fabs(o.dt_s - params.dt_s) <= 1e-9 * (1.0 + params.dt_s)))
      return Status::InvalidInput;
    if (!all_finite(o.semi_axes) || !(o.semi_axes.minCoeff() > 0.0) ||
        !(o.semi_axes.maxCoeff() < 1e3) || !std::isfinite(o.yaw_w) || !all_finite(o.v_w))
      return Status::InvalidInput;
    for (int k = 0; k <= n; ++k)
      if (!all_finite(o.p_w[k]) || !is_covariance(o.sigma_p_w[k])) return Status::InvalidInput;
  }
  return Status::Ok;
}

Status validate_static_boxes(const StaticBoxList& boxes) {
  for (const StaticBox& b : boxes)
    if (!all_finite(b.min_w) || !all_finite(b.max_w) || !(b.min_w.array() <= b.max_w.array()).all())
      return Status::InvalidInput;
  return Status::Ok;
}

CcMpc::CcMpc(const MpcParams& params) : params_(params) {
  params_status_ = validate(params_);
  if (params_status_ != Status::Ok) {
    // Keep a usable configuration so that the braking fallback has sane limits.
    params_ = MpcParams{};
  }
  chance_c_ = erfinv(1.0 - 2.0 * params_.collision_probability);
  process_noise_ = process_noise(params_);
  solver_.settings().max_iterations = params_.qp_max_iterations;
  reset();
}

void CcMpc::reset() {
  plan_valid_ = false;
  plan_age_ = 0;
  psi_bar_valid_ = false;
  last_active_valid_ = false;
  u_applied_.setZero();
  prepared_ = false;
  prepare_status_ = Status::NotReady;
  plan_.num_stages = params_.num_stages;
  plan_.dt_s = params_.dt_s;
  for (auto& x : plan_.x) x.setZero();
  for (auto& u : plan_.u) u.setZero();
  info_ = MpcInfo{};
}

void CcMpc::setup_static_faces(const StaticBoxList& statics) {
  MpcProblem& pb = problem_;
  const StaticObstacleParams& st = params_.static_obstacles;
  pb.num_static_boxes = statics.size();
  pb.static_faces_per_stage = 0;
  const bool active = st.enabled && !statics.empty();
  const double clearance = params_.mav_radius_m + st.margin_m;
  // Each stage's faces are built about a point on the MAV's side of every box: p_bar_k (the
  // shifted last plan) while the plan's path from the MAV to it meets no box, else the last
  // such point. A plan made before a wall was mapped may run through it; faces built about
  // its stages beyond the wall would hold them there.
  Vec3 reference = lin_.x[0].segment<3>(kPx);
  for (int k = 0; k <= pb.num_stages; ++k) {
    StaticFaces& faces = pb.static_faces[k];
    faces.count = 0;
    if (!active || k == 0) continue;  // stage 0 is the measured state: no row
    const Vec3 p_bar = lin_.x[k].segment<3>(kPx);
    bool crosses = false;
    for (const StaticBox& box : statics)
      if (segment_crosses_box(box, reference, p_bar)) {
        crosses = true;
        break;
      }
    if (!crosses) reference = p_bar;
    // Fixed for the step; the chance term unless StaticObstacleParams::position_uncertainty
    // is off.
    faces = static_free_region(statics, reference, pb.sigma_mav[k],
                               st.position_uncertainty ? pb.chance_c : 0.0, clearance,
                               st.search_radius_m, st.faces_per_stage);
    if (faces.count > pb.static_faces_per_stage) pb.static_faces_per_stage = faces.count;
  }
}

void CcMpc::setup_problem(const MavState& latest, const Goal& goal,
                          const PredictedObstacleList& obstacles, const StaticBoxList& statics) {
  const int n = params_.num_stages;
  MpcProblem& pb = problem_;
  pb.num_stages = n;
  pb.num_obstacles = obstacles.size();
  pb.goal_w = goal.p_w;
  pb.u_prev = u_applied_;
  pb.chance_c = chance_c_;
  pb.fov_enabled = params_.fov.enabled;
  const QpLayout layout = make_layout(params_, n, pb.num_obstacles, 0);  // the state rows' bounds
  for (int k = 0; k <= n; ++k)
    for (int s = 0; s < layout.state_rows_per_stage; ++s) {
      pb.state_min[k][s] = layout.state_min[s];
      pb.state_max[k][s] = layout.state_max[s];
    }
  for (int o = 0; o < pb.num_obstacles; ++o) {
    const PredictedObstacle& src = obstacles[o];
    MpcObstacleStages& dst = pb.obstacles[o];
    obstacle_ids_[o] = src.id;
    const Mat3 shape = ellipsoid_sqrt_shape(src.semi_axes, src.yaw_w, params_.mav_radius_m);
    for (int k = 0; k <= n; ++k) {
      dst.sqrt_shape[k] = shape;
      dst.p_w[k] = src.p_w[k];
      dst.sigma_p_w[k] = src.sigma_p_w[k];
    }
    const double r = params_.mav_radius_m, margin = params_.weights.collision_margin_m;
    if (params_.weights.collision_potential_ellipsoid) {
      // The potential's level set at r_o is the inflated ellipsoid grown by the margin, with
      // the horizontal semi-axis as the radius (collision_potential_ellipsoid in mpc_params).
      const double horizontal = src.semi_axes.head<2>().maxCoeff() + r;
      dst.logistic_radius_m = horizontal + margin;
      dst.logistic_vertical_scale = horizontal / (src.semi_axes.z() + r);
    } else {
      dst.logistic_radius_m = src.semi_axes.maxCoeff() + r + margin;
      dst.logistic_vertical_scale = 1.0;
    }
    dst.v_w = src.v_w;
    dst.braking = params_.braking.enabled && (src.dynamic || !params_.braking.dynamic_only) &&
                  !(src.coasting && params_.braking.skip_coasting);
  }
  // Eq. 18 along the shifted last plan, from the estimator's Gamma0.
  StateCovariance gamma = latest.gamma;
  pb.sigma_mav[0] = gamma.block<3, 3>(kPx, kPx);
  for (int k = 0; k < n; ++k) {
    gamma = propagate_covariance(lin_.a[k], gamma, process_noise_);
    pb.sigma_mav[k + 1] = gamma.block<3, 3>(kPx, kPx);
  }
  setup_static_faces(statics);
  // psi_bar (eq. 17, erratum 4) along the shifted last plan (yaw_reference.hpp).
  for (int k = 0; k <= n; ++k) {
    YawReferenceHistory history;
    history.valid = psi_bar_valid_;
    history.previous = psi_bar_prev_[k < n ? k + 1 : n];
    history.current_yaw = latest.x[kPsi];
    const Vec3* look_at =
        nearest_dynamic_obstacle(params_, obstacles, k, lin_.x[k].segment<3>(kPx));
    pb.psi_bar[k] = yaw_reference(params_, lin_.x[k], goal, history, look_at);
  }
}

Status CcMpc::prepare(const MavState& latest, const Goal& goal,
                      const PredictedObstacleList& obstacles) {
  return prepare(latest, goal, obstacles, kNoStaticBoxes);
}

Status CcMpc::prepare(const MavState& latest, const Goal& goal,
                      const PredictedObstacleList& obstacles, const StaticBoxList& statics) {
  prepared_ = false;
  if (plan_valid_ && ++plan_age_ >= params_.num_stages) plan_valid_ = false;
  if (params_status_ != Status::Ok) return prepare_status_ = params_status_;
  if (validate(latest) != Status::Ok || validate(goal) != Status::Ok ||
      validate_obstacles(obstacles, params_) != Status::Ok ||
      validate_static_boxes(statics) != Status::Ok)
    return prepare_status_ = Status::InvalidInput;

  const int n = params_.num_stages;
  lin_.num_stages = n;
  // Shift the last plan by its age (docs/design.md "Warm start"): repeat its last input at the end.
  if (plan_valid_) {
    for (int k = 0; k < n; ++k) lin_.u[k] = plan_.u[k + plan_age_ < n ? k + plan_age_ : n - 1];
    lin_.x[0] = plan_.x[plan_age_];
  } else {
    for (int k = 0; k < n; ++k) lin_.u[k].setZero();  // hover
    lin_.x[0] = latest.x;
  }
  linearize(params_, &lin_);
  setup_problem(latest, goal, obstacles, statics);
  condense(problem_, params_, lin_, &cqp_);
  shift_warm_start();
  // H and the bounds are final here (feedback changes g, l, u and the FOV rows only): the QP's
  // factorisation moves from the feedback phase to the preparation.
  solver_.prefactorise(cqp_.qp, &warm_);
  prepared_ = true;
  return prepare_status_ = Status::Ok;
}

void CcMpc::shift_warm_start() {
  warm_.clear();
  if (!last_active_valid_ || !plan_valid_ || plan_age_ != 1) return;
  const QpLayout& old = last_layout_;
  const QpLayout& now = cqp_.layout;
  if (old.num_stages != now.num_stages || old.state_rows_per_stage != now.state_rows_per_stage)
    return;
  const int n = now.num_stages;
  // The shifted plan's stage k was stage k + 1 of the last one; the last stage repeats.
  auto input_from = [n](int k) { return k + 1 < n ? k + 1 : n - 1; };  // inputs: k = 0..N-1
  auto row_from = [n](int k) { return k + 1 <= n ? k + 1 : n; };       // rows: k = 1..N
  auto shift_rows = [&](RowKind kind, int item_now, int item_old) {
    for (int k = 1; k <= n; ++k)
      warm_.rows[now.row(kind, k, item_now)] =
          last_active_.rows[old.row(kind, row_from(k), item_old)];
  };
  auto keep_slack = [&](VarKind kind, int item_now, int item_old) {
    warm_.bounds[now.slack_var(kind, item_now)] = last_active_.bounds[old.slack_var(kind, item_old)];
  };
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < kInputDim; ++i)
      warm_.bounds[now.input_var(k, i)] = last_active_.bounds[old.input_var(input_from(k), i)];
  for (int o = 0; o < now.num_obstacles; ++o) {
    int match = -1;
    for (int p = 0; p < old.num_obstacles; ++p)
      if (last_obstacle_ids_[p] == obstacle_ids_[o]) match = p;
    if (match < 0) continue;
    keep_slack(VarKind::ChanceSlack, o, match);
    shift_rows(RowKind::Chance, o, match);
    if (!now.has_rows(RowKind::Braking) || !old.has_rows(RowKind::Braking)) continue;
    keep_slack(VarKind::BrakingSlack, o, match);
    shift_rows(RowKind::Braking, o, match);
  }
  keep_slack(VarKind::FovSlack, 0, 0);
  for (int s = 0; s < now.state_rows_per_stage; ++s) shift_rows(RowKind::State, s, s);
  // Static faces: the same box at the same face slot of the shifted stage.
  if (now.has_static_slack() && old.has_static_slack()) {
    keep_slack(VarKind::StaticSlack, 0, 0);
    for (int k = 1; k <= n; ++k) {
      const StaticFaces& faces = problem_.static_faces[k];
      const int from = row_from(k);
      for (int j = 0; j < faces.count && j < last_static_count_[from]; ++j)
        if (last_static_ids_[from][j] == faces.face[j].box_id)
          warm_.rows[now.row(RowKind::Static, k, j)] =
              last_active_.rows[old.row(RowKind::Static, from, j)];
    }
  }
  if (now.has_rows(RowKind::Fov) && old.has_rows(RowKind::Fov))
    for (int j = 0; j < kNumFovPlanes; ++j) shift_rows(RowKind::Fov, j, j);
}

bool CcMpc::solve_iteration(const MavState& state, bool first, bool globalise) {
  StateVector dx0 = state.x - lin_.x[0];
  dx0[kPsi] = angle_difference(state.x[kPsi], lin_.x[0][kPsi]);
  embed_initial_state(&problem_, lin_, dx0, StateBoundRelaxation::Keep, nullptr, &cqp_);
  if (first) cqp_.relaxed_state_rows = 0;
  if (first && free_response_violates_state_rows(cqp_)) {
    // The first QP of a step may widen the state rows that x0 makes infeasible
    // (condensing.hpp): no further than braking from x0 also exceeds them. Flown only then:
    // most steps violate nothing.
    braking_flight_[0] = state.x;
    for (int k = 0; k < lin_.num_stages; ++k)
      braking_flight_[k + 1] =
          rk4_step(braking_flight_[k], braking_command(braking_flight_[k], params_.limits),
                   params_.dt_s, params_.rk4_substeps, params_.model);
    embed_initial_state(&problem_, lin_, dx0, StateBoundRelaxation::BrakingEnvelope,
                        braking_flight_, &cqp_);
  }
  qp::QpStatus qs = solver_.solve(cqp_.qp, &warm_);
  ++info_.sqp_iterations;
  info_.qp_iterations += solver_.info().iterations;
  if (first && qs == qp::QpStatus::PrimalInfeasible) {
    // The linearisation about the shifted plan is not the braking flight: widen to the free
    // response, which is always feasible, and solve again.
    embed_initial_state(&problem_, lin_, dx0, StateBoundRelaxation::FreeResponse, nullptr, &cqp_);
    qs = solver_.solve(cqp_.qp, &warm_);
    info_.qp_iterations += solver_.info().iterations;
    info_.relaxed_to_free_response = true;
  }
  info_.qp_status = qs;
  if (qs != qp::QpStatus::Solved) return false;
  const QpLayout& layout = cqp_.layout;
  const auto& z = solver_.solution().x;
  for (int i = 0; i < layout.num_vars; ++i)
    if (!std::isfinite(z(i))) return false;
  const int n = layout.num_stages;
  double step = 0.0;
  for (int k = 0; k < n; ++k)
    step = std::fmax(step, z.segment<kInputDim>(layout.input_var(k, 0)).cwiseAbs().maxCoeff());
  info_.step_inf_norm = step;
  last_active_ = solver_.solution().active;
  warm_ = last_active_;  // an extra SQP iteration starts from this active set
  if (globalise) return line_search(state, first);
  candidate_.num_stages = n;
  candidate_.dt_s = params_.dt_s;
  candidate_.t0_s = state.t_s;
  for (int k = 0; k < n; ++k) {
    const InputVector du = z.segment<kInputDim>(layout.input_var(k, 0));
    // The QP keeps u within bounds up to its tolerance; the clamp makes it exact.
    candidate_.u[k] = clamp_command(lin_.u[k] + du, params_.limits);
  }
  for (int s = 0; s < layout.num_slacks(); ++s)
    candidate_slack_[s] = std::fmax(0.0, z(layout.slot_var(s)));
  candidate_.x[0] = state.x;
  roll_out(params_, n, candidate_.u, candidate_.x);
  return true;
}

// Armijo backtracking on M of merit.hpp along the QP step (dU, s_qp - s*). Returns false when
// no trial decreases M enough: the iterate stays (a later iteration) or the full step is taken
// (the first, whose QP is linearised about the shifted plan rather than the current iterate).
bool CcMpc::line_search(const MavState& state, bool first) {
  constexpr int kMaxBacktracks = 30;
  constexpr double kArmijo = 1e-4;
  constexpr double kRoundOff = 1e-13;  // merit changes below this (relative) are noise
  const QpLayout& layout = cqp_.layout;
  const int n = layout.num_stages;
  const qp::QpSolution<kMaxQpVars, kMaxQpRows>& sol = solver_.solution();
  const auto& z = sol.x;
  if (first) {  // the current iterate: the linearisation's inputs flown from the state
    candidate_.num_stages = n;
    candidate_.dt_s = params_.dt_s;
    candidate_.t0_s = state.t_s;
    for (int k = 0; k < n; ++k) candidate_.u[k] = lin_.u[k];
    candidate_.x[0] = state.x;
    roll_out(params_, n, candidate_.u, candidate_.x);
  }
  // nu above the state rows' multipliers makes the QP step a descent direction of M.
  for (int r = layout.rows_begin(RowKind::State); r < layout.rows_end(RowKind::State); ++r)
    merit_penalty_ = std::fmax(merit_penalty_, 2.0 * std::fabs(sol.y_rows(r)));
  info_.merit_penalty = merit_penalty_;
  const MeritValue now =
      evaluate_merit(problem_, params_, layout, candidate_.x, candidate_.u, merit_penalty_);
  // Directional derivative of M: the QP's gradient along dU, the slack cost's along s_qp - s*,
  // and -nu V (the linearised state rows hold after the step).
  double slope = -merit_penalty_ * now.state_violation;
  for (int i = 0; i < layout.num_inputs; ++i) slope += cqp_.qp.g(i) * z(i);
  for (int s = 0; s < layout.num_slacks(); ++s) {
    const SlackPenalty penalty = slack_penalty(layout, params_, s);
    slope += (penalty.l1 + 2.0 * penalty.quadratic * now.slacks[s]) *
             (std::fmax(0.0, z(layout.slot_var(s))) - now.slacks[s]);
  }
  trial_.num_stages = n;
  trial_.dt_s = params_.dt_s;
  trial_.t0_s = state.t_s;
  trial_.x[0] = state.x;
  double alpha = 1.0;
  for (int t = 0; t < kMaxBacktracks; ++t, alpha *= 0.5) {
    for (int k = 0; k < n; ++k)
      trial_.u[k] = clamp_command(
          lin_.u[k] + alpha * z.segment<kInputDim>(layout.input_var(k, 0)), params_.limits);
    roll_out(params_, n, trial_.u, trial_.x);
    const MeritValue m =
        evaluate_merit(problem_, params_, layout, trial_.x, trial_.u, merit_penalty_);
    if (m.merit <= now.merit + kArmijo * alpha * slope + kRoundOff * (1.0 + std::fabs(now.merit))) {
      candidate_ = trial_;
      for (int s = 0; s < layout.num_slacks(); ++s) candidate_slack_[s] = m.slacks[s];
      info_.step_length = alpha;
      return true;
    }
  }
  if (!first) return false;
  for (int k = 0; k < n; ++k)
    candidate_.u[k] =
        clamp_command(lin_.u[k] + z.segment<kInputDim>(layout.input_var(k, 0)), params_.limits);
  roll_out(params_, n, candidate_.u, candidate_.x);
  const MeritValue full =
      evaluate_merit(problem_, params_, layout, candidate_.x, candidate_.u, merit_penalty_);
  for (int s = 0; s < layout.num_slacks(); ++s) candidate_slack_[s] = full.slacks[s];
  info_.step_length = 1.0;
  return true;
}

void CcMpc::finish_success(const MavState& state) {
  const QpLayout& layout = cqp_.layout;
  const int n = layout.num_stages;
  plan_ = candidate_;
  plan_valid_ = true;
  plan_age_ = 0;
  last_active_valid_ = true;
  last_layout_ = layout;
  for (int o = 0; o < layout.num_obstacles; ++o) last_obstacle_ids_[o] = obstacle_ids_[o];
  for (int k = 0; k <= n; ++k) psi_bar_prev_[k] = problem_.psi_bar[k];
  psi_bar_valid_ = true;

  info_.status = Status::Ok;
  info_.fallback = false;
  info_.fallback_kind = FallbackKind::None;
  info_.plan_age = 0;
  info_.relaxed_state_rows = cqp_.relaxed_state_rows;
  info_.objective = layout_objective(problem_, params_, layout, plan_.x, plan_.u, candidate_slack_);
  info_.max_obstacle_slack = 0.0;
  for (int o = 0; o < layout.num_obstacles; ++o)
    info_.max_obstacle_slack = std::fmax(info_.max_obstacle_slack,
                                         candidate_slack_[layout.slack_slot(VarKind::ChanceSlack, o)]);
  info_.fov_slack = candidate_slack_[layout.slack_slot(VarKind::FovSlack)];
  info_.max_braking_slack = 0.0;
  for (int o = 0; o < layout.num_braking; ++o)
    info_.max_braking_slack = std::fmax(
        info_.max_braking_slack, candidate_slack_[layout.slack_slot(VarKind::BrakingSlack, o)]);
  info_.static_slack = layout.has_static_slack()
                           ? candidate_slack_[layout.slack_slot(VarKind::StaticSlack)]
                           : 0.0;
  for (int k = 0; k <= n; ++k) {
    last_static_count_[k] = problem_.static_faces[k].count;
    for (int j = 0; j < problem_.static_faces[k].count; ++j)
      last_static_ids_[k][j] = problem_.static_faces[k].face[j].box_id;
  }
  // Margins of the nonlinear constraints along the plan actually returned.
  double chance = INFINITY, fov = INFINITY, statics = INFINITY, state_violation = 0.0;
  for (int k = 1; k <= n; ++k) {
    const Vec3 p = plan_.x[k].segment<3>(kPx);
    for (int o = 0; o < layout.num_obstacles; ++o) {
      const MpcObstacleStages& ob = problem_.obstacles[o];
      chance = std::fmin(chance, evaluate_chance_constraint(p, ob.p_w[k], ob.sqrt_shape[k],
                                                            problem_.sigma_mav[k] + ob.sigma_p_w[k],
                                                            chance_c_)
                                     .g);
    }
    if (problem_.fov_enabled) fov = std::fmin(fov, fov_margin(problem_.fov, p));
    statics = std::fmin(statics, static_faces_margin(problem_.static_faces[k], p));
    for (int s = 0; s < layout.state_rows_per_stage; ++s) {
      // Against the true limits, not the relaxed ones: a relaxation shows here.
      const double v = state_row_value(layout, s, plan_.x[k]);
      state_violation = std::fmax(state_violation, std::fmax(layout.state_min[s] - v,
                                                             v - layout.state_max[s]));
    }
  }
  info_.min_chance_margin = layout.num_obstacles > 0 ? chance : INFINITY;
  info_.min_fov_margin = fov;
  info_.min_static_margin = statics;
  info_.max_state_violation = state_violation;
  (void)state;
}

Status CcMpc::feedback(const MavState& state, InputVector* command) {
  info_ = MpcInfo{};
  info_.num_obstacles = problem_.num_obstacles;
  info_.num_static_boxes = problem_.num_static_boxes;
  for (int k = 1; k <= problem_.num_stages; ++k)
    info_.num_static_faces += problem_.static_faces[k].count;
  const bool state_ok = validate(state) == Status::Ok;
  if (!prepared_ || !state_ok) {
    const Status s = !state_ok ? Status::InvalidInput
                               : (prepare_status_ == Status::Ok ? Status::NotReady : prepare_status_);
    apply_fallback(state_ok ? &state : nullptr, s, command);
    return s;
  }
  prepared_ = false;  // one feedback per preparation
  info_.qp_variables = cqp_.layout.num_vars;
  info_.qp_rows = cqp_.layout.num_rows;
  for (int o = 0; o < problem_.num_obstacles; ++o) {
    const MpcObstacleStages& ob = problem_.obstacles[o];
    if ((ob.sqrt_shape[0] * (state.x.segment<3>(kPx) - ob.p_w[0])).norm() < 1.0)
      info_.inside_obstacle = true;
  }
  // FOV half-spaces from the pose at planning time (eq. 16).
  if (problem_.fov_enabled) {
    const Mat3 r_wb = rotation_from_euler(EulerZyx{state.x[kPhi], state.x[kTheta], state.x[kPsi]});
    problem_.fov = fov_half_spaces(state.x.segment<3>(kPx), r_wb, params_.fov);
  }
  const bool globalise = params_.max_sqp_iterations > 1 && params_.sqp_line_search;
  merit_penalty_ = params_.weights.slack_l1;
  if (!solve_iteration(state, true, globalise)) {
    apply_fallback(&state, status_from_qp(info_.qp_status), command);
    return info_.status;
  }
  if (observer_) observer_(observer_context_, 1, candidate_, info_);
  // Optional extra SQP iterations: relinearise about the new iterate, same fixed data.
  for (int it = 1; it < params_.max_sqp_iterations; ++it) {
    if (info_.step_inf_norm <= params_.sqp_step_tolerance) break;
    lin_.x[0] = state.x;
    for (int k = 0; k < lin_.num_stages; ++k) lin_.u[k] = candidate_.u[k];
    linearize(params_, &lin_);
    condense(problem_, params_, lin_, &cqp_);
    if (!solve_iteration(state, false, globalise)) break;  // keep the last good iterate
    if (observer_) observer_(observer_context_, it + 1, candidate_, info_);
  }
  finish_success(state);
  *command = plan_.u[0];
  u_applied_ = *command;
  return info_.status;
}

Status CcMpc::step(const MavState& state, const Goal& goal,
                   const PredictedObstacleList& obstacles, InputVector* command) {
  return step(state, goal, obstacles, kNoStaticBoxes, command);
}

Status CcMpc::step(const MavState& state, const Goal& goal,
                   const PredictedObstacleList& obstacles, const StaticBoxList& statics,
                   InputVector* command) {
  prepare(state, goal, obstacles, statics);
  return feedback(state, command);
}

void CcMpc::apply_fallback(const MavState* state, Status status, InputVector* command) {
  info_.status = status;
  info_.fallback = true;
  info_.plan_age = plan_age_;
  last_active_valid_ = false;
  InputVector u;
  if (plan_valid_ && plan_age_ < params_.num_stages) {
    u = plan_.u[plan_age_];
    info_.fallback_kind = FallbackKind::ShiftedPlan;
  } else {
    plan_valid_ = false;
    u = state ? braking_command(state->x, params_.limits) : InputVector::Zero();
    info_.fallback_kind = FallbackKind::Brake;
  }
  *command = clamp_command(u, params_.limits);
  u_applied_ = *command;
}

}  // namespace dodge::plan
