#pragma once
// CcMpc: the chance-constrained MPC of the paper's §IV solved by a real-time-iteration SQP
// (Gauss-Newton, condensed, one active-set QP per iteration).
//
//   prepare(latest, goal, obstacles[, statics])
//                                     before the state arrives: shift the last plan, linearise
//                                     the dynamics and constraints along it, propagate Gamma
//                                     (eq. 18), fix psi_bar and the static obstacles' faces
//                                     (static_constraint.hpp), condense.
//   feedback(state, &u)               when it arrives: embed x0, build the FOV rows from the
//                                     pose, solve the warm-started QP, output u0 (and run the
//                                     optional extra SQP iterations).
//   step(state, goal, obstacles[, statics], &u)
//                                     both, for callers that have everything at once.
//
// Every call reports status, QP iterations, slacks, constraint margins and whether a fallback
// was used (info()). Commands are always finite and inside the input bounds: when the QP fails
// or an input is invalid, the last plan is followed while it lasts, then a braking command
// brings the MAV to hover. The object is ~2 MB (fixed-size workspace): place it in static
// storage or on the heap.
#include "dodge/plan/condensing.hpp"
#include "dodge/plan/linearization.hpp"
#include "dodge/plan/mpc_params.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/plan/mpc_qp_solver.hpp"
#include "dodge/prediction.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

enum class FallbackKind : unsigned char {
  None = 0,     // the command is u0 of the plan this step solved
  ShiftedPlan,  // the previous plan's input for this time
  Brake,        // no plan left: braking toward hover
};
const char* to_string(FallbackKind kind);

struct MpcPlan {
  int num_stages = 0;
  double dt_s = 0.0;
  double t0_s = 0.0;                 // time of x[0]
  StateVector x[kMaxHorizon + 1];    // planned states, x[0] = the state estimate
  InputVector u[kMaxHorizon];        // planned inputs
};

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

// validate(const MpcParams&) is in mpc_params.hpp.
// Finite values, num_stages >= N and dt equal to the MPC's, positive semi-axes, SPD covariances.
Status validate_obstacles(const PredictedObstacleList& obstacles, const MpcParams& params);
// Finite corners with min_w <= max_w in every axis.
Status validate_static_boxes(const StaticBoxList& boxes);

// Called by feedback() after each SQP iterate (iteration 1 = the first QP's), with the iterate
// and the step's info so far (merit_penalty, step_length, step_inf_norm of that iterate): for
// convergence logs and tests. A plain function pointer and context: nothing allocated or captured.
using SqpIterateObserver = void (*)(void* context, int iteration, const MpcPlan& iterate,
                                    const MpcInfo& info);

class CcMpc {
 public:
  using QpSolverType = MpcQpSolver;

  explicit CcMpc(const MpcParams& params = MpcParams{});
  CcMpc(const CcMpc&) = delete;
  CcMpc& operator=(const CcMpc&) = delete;

  // InvalidInput when the constructor's parameters failed validate(); every call then brakes.
  Status init_status() const { return params_status_; }
  const MpcParams& params() const { return params_; }

  // Without statics: no static obstacles (an empty list).
  Status prepare(const MavState& latest, const Goal& goal, const PredictedObstacleList& obstacles);
  // statics: nearest first (static_obstacle.hpp); only the per-stage faces are kept, so the
  // caller's list may change after the call.
  Status prepare(const MavState& latest, const Goal& goal, const PredictedObstacleList& obstacles,
                 const StaticBoxList& statics);
  Status feedback(const MavState& state, InputVector* command);
  Status step(const MavState& state, const Goal& goal, const PredictedObstacleList& obstacles,
              InputVector* command);
  Status step(const MavState& state, const Goal& goal, const PredictedObstacleList& obstacles,
              const StaticBoxList& statics, InputVector* command);

  // Forgets the plan, the warm start and the last command (e.g. after landing).
  void reset();
  // nullptr (the default) observes nothing.
  void set_iterate_observer(SqpIterateObserver observer, void* context) {
    observer_ = observer;
    observer_context_ = context;
  }

  const MpcPlan& plan() const { return plan_; }
  bool has_plan() const { return plan_valid_; }
  const MpcInfo& info() const { return info_; }
  // The step's fixed data and the last QP, for tests and logs.
  const MpcProblem& problem() const { return problem_; }
  const CondensedQp& condensed_qp() const { return cqp_; }
  const QpSolverType& qp_solver() const { return solver_; }

 private:
  void setup_problem(const MavState& latest, const Goal& goal,
                     const PredictedObstacleList& obstacles, const StaticBoxList& statics);
  void setup_static_faces(const StaticBoxList& statics);
  void shift_warm_start();
  bool solve_iteration(const MavState& state, bool first, bool globalise);
  bool line_search(const MavState& state, bool first);
  void finish_success(const MavState& state);
  void apply_fallback(const MavState* state, Status status, InputVector* command);

  MpcParams params_;
  Status params_status_ = Status::Ok;
  double chance_c_ = 0.0;
  StateCovariance process_noise_ = StateCovariance::Zero();

  QpSolverType solver_;
  Linearization lin_;
  MpcProblem problem_;
  CondensedQp cqp_;
  MpcActiveSet warm_;          // the warm start handed to the next solve
  MpcActiveSet last_active_;   // the last solved QP's active set
  bool last_active_valid_ = false;
  QpLayout last_layout_;
  int last_obstacle_ids_[kMaxMpcObstacles] = {};
  int obstacle_ids_[kMaxMpcObstacles] = {};
  // The static faces' box ids per stage of the last solved QP (warm start matching).
  int last_static_ids_[kMaxHorizon + 1][kMaxStaticFacesPerStage] = {};
  int last_static_count_[kMaxHorizon + 1] = {};

  MpcPlan plan_;
  MpcPlan candidate_;          // the SQP's iterate
  MpcPlan trial_;              // the line search's trial point
  StateVector braking_flight_[kMaxHorizon + 1];  // braking_command flown from x0 (state rows)
  double merit_penalty_ = 0.0; // nu of merit.hpp, non-decreasing within a step
  double candidate_slack_[kMaxSlacks] = {};  // chance, FOV, braking, static (QpLayout order)
  bool plan_valid_ = false;
  int plan_age_ = 0;
  double psi_bar_prev_[kMaxHorizon + 1] = {};
  bool psi_bar_valid_ = false;
  InputVector u_applied_ = InputVector::Zero();
  bool prepared_ = false;
  Status prepare_status_ = Status::NotReady;
  MpcInfo info_;
  SqpIterateObserver observer_ = nullptr;
  void* observer_context_ = nullptr;
};

}  // namespace dodge::plan
