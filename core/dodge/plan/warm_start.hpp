#pragma once
// The QP's warm start across MPC steps (docs/design.md "Warm start"): the last solved QP's
// active set, shifted by one stage like the plan, with each obstacle's rows and slacks matched
// by track id and each static face by box id and slot. Where nothing matches, the constraint
// starts inactive.
#include "dodge/plan/condensing.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/plan/qp_layout.hpp"

namespace dodge::plan {

class MpcWarmStart {
 public:
  // Nothing to shift from (reset, a fallback).
  void forget() { valid_ = false; }
  // After each solved QP of a step: its active set (also the start of the step's next QP).
  void record_active_set(const MpcActiveSet& active) { active_ = active; }
  const MpcActiveSet& active_set() const { return active_; }
  // After a step that produced a plan: the layout, the obstacles' track ids and the static
  // faces' box ids that the recorded active set belongs to.
  void record_step(const QpLayout& layout, const int* obstacle_ids, const MpcProblem& problem);

  // The warm start of the QP with layout now, obstacle_ids and problem's faces: the recorded
  // active set shifted by one stage when plan_shifted_by_one (the plan was made the step
  // before) and the horizon and state rows are the same; else cleared (a cold start).
  void shift(bool plan_shifted_by_one, const QpLayout& now, const int* obstacle_ids,
             const MpcProblem& problem, MpcActiveSet* warm) const;

 private:
  MpcActiveSet active_;
  bool valid_ = false;
  QpLayout layout_;
  int obstacle_ids_[kMaxMpcObstacles] = {};
  // The static faces' box ids per stage.
  int static_ids_[kMaxHorizon + 1][kMaxStaticFacesPerStage] = {};
  int static_count_[kMaxHorizon + 1] = {};
};

}  // namespace dodge::plan
