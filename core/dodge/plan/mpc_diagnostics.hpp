#pragma once
// What a step reports about its problem and its plan (MpcInfo of mpc_info.hpp): the slacks it
// used and the margins of the nonlinear constraints along the plan it returned, measured against
// the true limits, so that a relaxation or a slack shows.
#include "dodge/plan/mpc_info.hpp"
#include "dodge/plan/mpc_plan.hpp"
#include "dodge/plan/mpc_problem.hpp"
#include "dodge/plan/qp_layout.hpp"

namespace dodge::plan {

// Static faces over the stages 1..N of problem.
int count_static_faces(const MpcProblem& problem);

// Whether p_w is inside an obstacle's inflated ellipsoid at stage 0.
bool inside_any_obstacle(const MpcProblem& problem, const Vec3& p_w);

// The objective, the slacks (QpLayout slot order), the chance, FOV and static margins and the
// state rows' violation along plan, into info.
void report_plan(const MpcProblem& problem, const MpcParams& params, const QpLayout& layout,
                 const MpcPlan& plan, const double* slacks, MpcInfo* info);

}  // namespace dodge::plan
