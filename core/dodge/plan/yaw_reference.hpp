#pragma once
// The yaw reference psi_bar^k of eq. 17 (erratum 4, DESIGN.md "MPC formulation notes"), per stage
// of the last plan.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

// What psi_bar^k falls back to when the plan gives no direction.
struct YawReferenceHistory {
  bool valid = false;        // the previous step's references exist
  double previous = 0.0;     // the previous step's reference for this stage (shifted by one)
  double current_yaw = 0.0;  // the MAV's yaw now, when there is no previous reference
};

// psi_bar for the plan's state x at one stage, wrapped to (-pi, pi]:
//  - within yaw_reference_hold_goal_distance_m of the goal (horizontally): the goal's yaw if it
//    has one, else the previous reference. Close to the goal the plan's velocity is the arrival
//    or an overshoot's correction, and its direction swings by up to 180 deg: following it spun
//    the MAV beside the goal with its FOV rows (eq. 16) turned away from it (lab seeds 58, 67);
//  - else the plan's direction of motion when it is faster than yaw_reference_min_speed_mps;
//  - else the bearing to the goal when it is further than yaw_reference_min_goal_distance_m (a
//    goal behind the camera: turn toward it rather than deadlock against the FOV rows);
//  - else the goal's yaw, the previous reference, the current yaw.
double yaw_reference(const MpcParams& params, const StateVector& x, const Goal& goal,
                     const YawReferenceHistory& history);

}  // namespace dodge::plan
