#pragma once
// The yaw reference psi_bar^k of eq. 17 (erratum 4, docs/design.md "Yaw reference"), per stage
// of the last plan.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/prediction.hpp"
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
//    the MAV beside the goal with its FOV rows (eq. 16) turned away from it;
//  - else, for a goal to look toward (Goal::look_toward: a route's waypoint) further than
//    yaw_reference_min_goal_distance_m, the bearing to it;
//  - else the plan's direction of motion when it is faster than yaw_reference_min_speed_mps;
//  - else the bearing to the goal when it is further than yaw_reference_min_goal_distance_m (a
//    goal behind the camera: turn toward it rather than deadlock against the FOV rows);
//  - else the goal's yaw, the previous reference, the current yaw.
//  - then, away from the goal, turned toward look_at (when not null) by look_at_offset().
double yaw_reference(const MpcParams& params, const StateVector& x, const Goal& goal,
                     const YawReferenceHistory& history, const Vec3* look_at = nullptr);

// The angle added to a reference psi to look toward look_at_w from p_w: the bearing's offset
// from psi, clamped to +-yaw_look_at_max_offset_rad (so that the direction of motion stays
// inside the FOV rows of eq. 16) and scaled from 1 within yaw_look_at_near_m to 0 beyond
// yaw_look_at_far_m (horizontal distance).
double look_at_offset(const MpcParams& params, double psi, const Vec3& p_w, const Vec3& look_at_w);

// The predicted position at stage k of the dynamic obstacle horizontally nearest to p_w, or
// null when there is none or the look-at is off.
const Vec3* nearest_dynamic_obstacle(const MpcParams& params,
                                     const PredictedObstacleList& obstacles, int k,
                                     const Vec3& p_w);

}  // namespace dodge::plan
