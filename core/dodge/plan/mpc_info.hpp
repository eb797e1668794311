#pragma once
// MpcInfo: what one MPC step reports (CcMpc::info()): status, QP and SQP iterations, slacks,
// the constraint margins along the plan it returned (mpc_diagnostics.hpp) and whether a
// fallback was used.
#include "dodge/plan/fallback.hpp"
#include "dodge/qp/qp_types.hpp"
#include "dodge/status.hpp"

namespace dodge::plan {

struct MpcInfo {
  Status status = Status::NotReady;
  qp::QpStatus qp_status = qp::QpStatus::InvalidInput;
  int qp_iterations = 0;       // active-set changes, summed over the SQP iterations
  int sqp_iterations = 0;      // QPs solved in this step
  bool fallback = false;
  FallbackKind fallback_kind = FallbackKind::None;
  int plan_age = 0;            // steps since the plan in plan() was computed
  int num_obstacles = 0;
  int qp_variables = 0, qp_rows = 0;
  double objective = 0.0;      // the NLP objective along the plan this step solved
  double step_inf_norm = 0.0;  // |dU|_inf of the last SQP iteration
  double step_length = 1.0;    // line-search alpha of the last SQP iteration (1: full step)
  double merit_penalty = 0.0;  // nu of merit.hpp in the last line search (0: none ran)
  double max_obstacle_slack = 0.0;  // slack used by the chance rows (q-space units)
  double fov_slack = 0.0;           // slack used by the FOV rows, metres
  double max_braking_slack = 0.0;   // slack used by the braking rows, metres
  double static_slack = 0.0;        // largest slack used by the static-obstacle faces, metres
  double min_chance_margin = 0.0;   // min over obstacles and stages of g (erratum 3) on the plan
  double min_fov_margin = 0.0;      // min over stages of the FOV margin on the plan, metres
  // min over stages and faces of the static faces' margin on the plan, metres (+inf: no faces)
  double min_static_margin = 0.0;
  int num_static_boxes = 0;         // boxes handed to prepare()
  int num_static_faces = 0;         // faces built, summed over the stages
  double max_state_violation = 0.0; // of the velocity / workspace bounds on the plan
  int relaxed_state_rows = 0;       // state rows widened for x0 (condensing.hpp, relaxation)
  // The braking envelope's widening left the QP infeasible and the step widened the state
  // rows to the free response instead (StateBoundRelaxation::FreeResponse).
  bool relaxed_to_free_response = false;
  bool inside_obstacle = false;     // x0 is inside an obstacle's inflated ellipsoid
};

}  // namespace dodge::plan
