#include "dodge/plan/cc_mpc.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/math/erfinv.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/plan/discretization.hpp"
#include "dodge/plan/fallback.hpp"
#include "dodge/plan/fov.hpp"
#include "dodge/plan/mpc_diagnostics.hpp"
#include "dodge/plan/obstacle_stages.hpp"
#include "dodge/plan/uncertainty.hpp"
#include "dodge/plan/yaw_reference.hpp"
#include "dodge/validate.hpp"

namespace dodge::plan {

namespace {
// The statics of the overloads without them, built once rather than 14 kB per call.
const StaticBoxList kNoStaticBoxes{};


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


CcMpc::CcMpc(const MpcParams& params) : params_(params) {
  params_status_ = validate(params_);
  if (params_status_ == Status::Ok) params_status_ = validate_dims(params_);
  if (params_status_ != Status::Ok) {
    // Keep a usable configuration so that the braking fallback has sane limits.
    params_ = MpcParams{};
  }
  chance_c_ = erfinv(1.0 - 2.0 * params_.collision_probability);
  static_chance_c_ = erfinv(1.0 - 2.0 * params_.static_obstacles.collision_probability);
  process_noise_ = process_noise(params_);
  solver_.settings().max_iterations = params_.qp_max_iterations;
  reset();
}

void CcMpc::reset() {
  plan_valid_ = false;
  plan_age_ = 0;
  psi_bar_valid_ = false;
  warm_start_.forget();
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
    // Fixed for the step (StaticObstacleParams::position_uncertainty says which Sigma).
    const bool propagated = st.position_uncertainty == StaticFaceUncertainty::Propagated;
    const Mat3& sigma = propagated ? pb.sigma_mav[k] : pb.sigma_mav[0];
    const bool chance = st.position_uncertainty != StaticFaceUncertainty::Off;
    faces = static_free_region(statics, reference, sigma, st.box_uncertainty,
                               chance ? static_chance_c_ : 0.0, clearance,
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
    obstacle_ids_[o] = obstacles[o].id;
    set_obstacle_stages(obstacles[o], params_, &pb.obstacles[o]);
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
  warm_start_.shift(plan_valid_ && plan_age_ == 1, cqp_.layout, obstacle_ids_, problem_, &warm_);
  // H and the bounds are final here (feedback changes g, l, u and the FOV rows only): the QP's
  // factorisation moves from the feedback phase to the preparation.
  solver_.prefactorise(cqp_.qp, &warm_);
  prepared_ = true;
  return prepare_status_ = Status::Ok;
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
  warm_start_.record_active_set(solver_.solution().active);
  warm_ = warm_start_.active_set();  // an extra SQP iteration starts from this active set
  if (globalise) {
    const bool accepted = line_search_.search(problem_, params_, cqp_, solver_.solution(), lin_,
                                              state.t_s, state.x, first, &candidate_,
                                              candidate_slack_);
    info_.merit_penalty = line_search_.penalty();
    if (accepted) info_.step_length = line_search_.step_length();
    return accepted;
  }
  for (int k = 0; k < n; ++k) {
    const InputVector du = z.segment<kInputDim>(layout.input_var(k, 0));
    // The QP keeps u within bounds up to its tolerance; the clamp makes it exact.
    candidate_.u[k] = clamp_command(lin_.u[k] + du, params_.limits);
  }
  for (int s = 0; s < layout.num_slacks(); ++s)
    candidate_slack_[s] = std::fmax(0.0, z(layout.slot_var(s)));
  fly_plan(params_, n, state.t_s, state.x, &candidate_);
  return true;
}

void CcMpc::finish_success() {
  const QpLayout& layout = cqp_.layout;
  plan_ = candidate_;
  plan_valid_ = true;
  plan_age_ = 0;
  warm_start_.record_step(layout, obstacle_ids_, problem_);
  for (int k = 0; k <= layout.num_stages; ++k) psi_bar_prev_[k] = problem_.psi_bar[k];
  psi_bar_valid_ = true;

  info_.status = Status::Ok;
  info_.fallback = false;
  info_.fallback_kind = FallbackKind::None;
  info_.plan_age = 0;
  info_.relaxed_state_rows = cqp_.relaxed_state_rows;
  report_plan(problem_, params_, layout, plan_, candidate_slack_, &info_);
}

Status CcMpc::feedback(const MavState& state, InputVector* command) {
  info_ = MpcInfo{};
  info_.num_obstacles = problem_.num_obstacles;
  info_.num_static_boxes = problem_.num_static_boxes;
  info_.num_static_faces = count_static_faces(problem_);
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
  info_.inside_obstacle = inside_any_obstacle(problem_, state.x.segment<3>(kPx));
  // FOV half-spaces from the pose at planning time (eq. 16).
  if (problem_.fov_enabled) {
    const Mat3 r_wb = rotation_from_euler(EulerZyx{state.x[kPhi], state.x[kTheta], state.x[kPsi]});
    problem_.fov = fov_half_spaces(state.x.segment<3>(kPx), r_wb, params_.fov);
  }
  const bool globalise = params_.max_sqp_iterations > 1 && params_.sqp_line_search;
  line_search_.start_step(params_.weights.slack_l1);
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
  finish_success();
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
  warm_start_.forget();
  const FallbackCommand fallback = fallback_command(plan_valid_ ? &plan_ : nullptr, plan_age_,
                                                    state ? &state->x : nullptr, params_.limits);
  if (fallback.kind == FallbackKind::Brake) plan_valid_ = false;
  info_.fallback_kind = fallback.kind;
  *command = fallback.u;
  u_applied_ = *command;
}

}  // namespace dodge::plan
