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
#include "dodge/plan/line_search.hpp"
#include "dodge/plan/linearization.hpp"
#include "dodge/plan/mpc_info.hpp"
#include "dodge/plan/mpc_input_validation.hpp"
#include "dodge/plan/mpc_params.hpp"
#include "dodge/plan/mpc_plan.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/plan/mpc_qp_solver.hpp"
#include "dodge/plan/warm_start.hpp"
#include "dodge/prediction.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {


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

  // InvalidInput when the constructor's parameters failed validate() or validate_dims(); every
  // call then brakes.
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
  bool solve_iteration(const MavState& state, bool first, bool globalise);
  void finish_success();
  void apply_fallback(const MavState* state, Status status, InputVector* command);

  MpcParams params_;
  Status params_status_ = Status::Ok;
  double chance_c_ = 0.0;         // erfinv(1 - 2 delta), the moving obstacles' rows
  double static_chance_c_ = 0.0;  // the same for the static faces' delta
  StateCovariance process_noise_ = StateCovariance::Zero();

  QpSolverType solver_;
  Linearization lin_;
  MpcProblem problem_;
  CondensedQp cqp_;
  MpcActiveSet warm_;          // the warm start handed to the next solve
  MpcWarmStart warm_start_;    // the last solved QP's active set, to shift into warm_
  int obstacle_ids_[kMaxMpcObstacles] = {};

  MpcPlan plan_;
  MpcPlan candidate_;          // the SQP's iterate
  MeritLineSearch line_search_;
  StateVector braking_flight_[kMaxHorizon + 1];  // braking_command flown from x0 (state rows)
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
