#pragma once
// Sizes and parameters of the chance-constrained MPC (paper §IV;
// docs/design.md "MPC formulation"). Defaults follow the paper's setup (N = 25, dt = 60 ms,
// r = 0.4 m, delta = 0.03, 87 x 58 deg FOV with 5 m range) and Zhu & Alonso-Mora's Bebop tuning
// where the paper is silent.
#include "dodge/capacity.hpp"
#include "dodge/math/angles.hpp"
#include "dodge/plan/bebop_model.hpp"
#include "dodge/plan/mpc_dims.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

// Cost weights. Every cost term is a weighted square of a residual: J = w r^2.
struct MpcWeights {
  double goal_terminal = 8.0;      // Q_g on |p_N - p_g|^2 (eq. 13), 1/m^2
  double goal_stage = 0.2;         // the same on every stage, scaled by 1/N (steadies the hold)
  double velocity_terminal = 1.0;  // |v_N|^2 at the goal horizon end, s^2/m^2
  double input_tilt = 2.0;         // Q_u on phi_c, theta_c (eq. 14), 1/rad^2
  double input_vz = 1.0;           // Q_u on vz_c, s^2/m^2
  double input_yaw_rate = 0.2;     // Q_u on psi_rate_c, s^2/rad^2
  double rate_tilt = 20.0;         // (u_k - u_{k-1})^2 on phi_c, theta_c: smooth commands
  double rate_vz = 2.0;
  double rate_yaw_rate = 0.5;
  double yaw = 1.0;                // Q_psi on wrap(psi_k - psi_bar_k)^2 (eq. 17, erratum 4)
  double collision = 4.0;          // Q_o of the logistic potential (eq. 15)
  double collision_lambda = 4.0;   // lambda_o, 1/m
  double collision_margin_m = 0.3; // r_o = max semi-axis + MAV radius + this
  // Eq. 15's d is the paper's Euclidean distance, so its level sets are spheres, and r_o from
  // a person's largest semi-axis (the vertical, ~1.5 m) makes a 2.2 m sphere: it pushes the MAV
  // 2.2 m away sideways from a person 0.8 m wide. true (default): d scales the vertical offset
  // by (a_xy + r) / (a_z + r) and r_o = a_xy + r + margin, so the potential's level sets are
  // the inflated ellipsoid (erratum 3) grown by the margin, a_xy the larger horizontal
  // semi-axis (docs/tuning.md "2026-12-14: ellipsoidal logistic potential"). false: the
  // paper's sphere.
  bool collision_potential_ellipsoid = true;
  double slack_l1 = 2000.0;        // exact penalty on the chance / FOV slacks (erratum 7)
  double slack_quadratic = 200.0;  // small quadratic term keeps the QP strictly convex
};

// The camera's field of view for eq. 16, in the body frame (x optical axis).
struct FovParams {
  bool enabled = true;
  double half_angle_horizontal_rad = deg_to_rad(87.0 / 2.0);
  double half_angle_vertical_rad = deg_to_rad(58.0 / 2.0);
  double range_m = 5.0;
  // The side planes are moved out by this much so that the ball the MAV occupies around the
  // camera (known free space) is inside the FOV region. Without it the apex pins the MAV: it can
  // never descend, back off or slide sideways without slack (a hover below the goal deadlocks).
  double free_radius_m = 0.4;
};

// An axis-aligned workspace box in W (a room or corridor); +-infinity removes a side.
struct WorkspaceBox {
  Vec3 min_w = Vec3(-1e9, -1e9, 0.3);   // altitude floor 0.3 m
  Vec3 max_w = Vec3(1e9, 1e9, 3.0);     // ceiling 3 m
};

// Braking feasibility toward dynamic obstacles (braking_constraint.hpp): the closing speed is
// bounded by what the MAV can still brake from before the inflated ellipsoid.
//
// Off by default: the MAV answers a braking row it cannot meet by a hard swerve, at corridor
// speed toward a wall (docs/tuning.md "2026-12-14: braking rows, off"). Kept, tested: a user
// whose obstacles' predictions are poor (sharp turns in view) would turn it on.
struct BrakingParams {
  bool enabled = false;
  // a = this x g tan(max tilt): 12 deg gives 2.09 m/s^2 at steady tilt; the fraction leaves
  // room for the disturbance and for the attitude's first-order lag.
  double deceleration_fraction = 0.7;
  // t_r: the attitude's time constant (~0.23 s) plus half a control period, rounded up.
  double reaction_time_s = 0.3;
  double margin_m = 0.0;    // m: the chance row carries the uncertainty margin
  double gate_miss_q = 1.5; // relative lines missing by more (q units: inflated radii) are free
  // Static tracks' predictions do not move: the chance row is enough for them.
  bool dynamic_only = true;
  // A coasting track's velocity is a stale estimate (and false tracks coast): no braking rows.
  bool skip_coasting = true;
};

// Static obstacles (static_obstacle.hpp): the separating half-spaces of static_constraint.hpp,
// one shared slack with its own exact penalty, larger than the chance / FOV slacks' because a
// wall, unlike a walker's prediction, is where the map says it is.
struct StaticObstacleParams {
  bool enabled = true;
  int faces_per_stage = 4;        // F <= kMaxStaticFacesPerStage: faces of each stage's region
  // Kept beyond the MAV radius r and the chance term (position_uncertainty): the map's boxes
  // already cover what their cells saw.
  double margin_m = 0.0;
  double search_radius_m = 3.0;   // boxes farther from p_bar_k than this give no face
  // true: each face keeps c sqrt(2 n^T Sigma_k n) more, Sigma_k the MAV's propagated position
  // covariance (the chance form of eq. 11 for a half-space, exact for a plane): the distance
  // kept grows along the horizon as the prediction's uncertainty does, so the plan slows for a
  // corner it cannot see round. false keeps r + margin_m only (the map is built from the same
  // estimated poses as the state, so their errors are partly common).
  bool position_uncertainty = true;
  double slack_l1 = 1e4;          // exact penalty on the static slack, 1/m
  double slack_quadratic = 1e3;   // its quadratic term, 1/m^2
};

struct MpcParams {
  int num_stages = kMaxHorizon;   // N <= kMaxHorizon
  double dt_s = 0.06;             // stage spacing
  int rk4_substeps = 2;           // RK4 steps per stage in the discretisation
  double mav_radius_m = 0.4;      // r
  double collision_probability = 0.03;  // delta (eq. 11)
  BebopModelParams model{};
  BebopLimits limits{};
  WorkspaceBox workspace{};
  FovParams fov{};
  MpcWeights weights{};
  BrakingParams braking{};
  StaticObstacleParams static_obstacles{};
  // Process noise W per stage (eq. 18), as standard deviations.
  double process_noise_p_m = 0.005;
  double process_noise_v_mps = 0.03;
  double process_noise_att_rad = deg_to_rad(0.5);
  // psi_bar follows the plan's velocity above this speed, else the bearing to the goal
  // (docs/design.md "Yaw reference"), else it keeps its previous value (erratum 4).
  double yaw_reference_min_speed_mps = 0.2;
  double yaw_reference_min_goal_distance_m = 0.5;
  // Within this horizontal distance of the goal psi_bar holds (the goal's yaw or the previous
  // reference) instead of following the arrival's velocity (yaw_reference.hpp). 0: off.
  double yaw_reference_hold_goal_distance_m = 1.0;
  // Look-at (yaw_reference.hpp): psi_bar turns from the rule above toward the nearest dynamic
  // obstacle's predicted position, by at most this angle, so that a walker being sidestepped
  // stays in the camera's view rather than leaving it sideways and coasting. Full within
  // yaw_look_at_near_m (horizontal, stage by stage), fading to none at yaw_look_at_far_m.
  // 0: off (the default: eq. 17's direction of motion). It keeps walkers in view but turns
  // the MAV toward walkers it would otherwise climb over. Radians.
  // docs/tuning.md "2026-12-14: look-at yaw reference, off"
  double yaw_look_at_max_offset_rad = 0.0;
  double yaw_look_at_near_m = 2.5;
  double yaw_look_at_far_m = 4.0;
  // SQP: iterations per step (1 = RTI). Stops earlier when the step is below the tolerance.
  int max_sqp_iterations = 1;
  double sqp_step_tolerance = 1e-8;  // inf-norm of the input correction
  // Iterated SQP (max_sqp_iterations > 1) only: backtracking along each QP step on the
  // exact-penalty merit (merit.hpp), so that it descends from its guess rather than jumping to
  // wherever the full step lands. RTI (one iteration) always takes the full step.
  bool sqp_line_search = true;
  // QP solver iterations per solve.
  int qp_max_iterations = 400;
};

}  // namespace dodge::plan
