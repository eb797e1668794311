#pragma once
// The data one MPC step holds fixed while it iterates (paper §IV): the goal, the obstacles'
// inflated ellipsoids and covariances per stage, the MAV's propagated position covariance
// Sigma^k (eq. 18), the yaw reference psi_bar^k (eq. 17, erratum 4), the FOV half-spaces
// (eq. 16), the static obstacles' faces per stage (static_constraint.hpp) and the previous
// command (input-rate cost). The SQP linearises around a trajectory
// and these stay constant, so the step solves one well-defined NLP.
#include "dodge/plan/fov.hpp"
#include "dodge/plan/mpc_params.hpp"
#include "dodge/plan/static_constraint.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

struct MpcObstacleStages {
  Mat3 sqrt_shape[kMaxHorizon + 1];  // Omega^{1/2} per stage (erratum 3)
  Vec3 p_w[kMaxHorizon + 1];         // predicted centre per stage
  Mat3 sigma_p_w[kMaxHorizon + 1];   // predicted position covariance per stage
  double logistic_radius_m = 0.0;    // r_o of eq. 15
  Vec3 v_w = Vec3::Zero();           // the track's velocity (the prediction's, constant)
  bool braking = false;              // braking rows apply (braking_constraint.hpp)
  // d of eq. 15 measures the vertical offset times this (1: the paper's sphere; see
  // MpcWeights::collision_potential_ellipsoid).
  double logistic_vertical_scale = 1.0;
};

struct MpcProblem {
  int num_stages = 0;
  int num_obstacles = 0;
  Vec3 goal_w = Vec3::Zero();
  MpcObstacleStages obstacles[kMaxMpcObstacles];
  Mat3 sigma_mav[kMaxHorizon + 1];   // Sigma^k: the position block of Gamma^k
  double psi_bar[kMaxHorizon + 1];   // yaw reference per stage
  InputVector u_prev = InputVector::Zero();  // the command applied before stage 0
  bool fov_enabled = false;
  FovHalfSpaces fov{};
  double chance_c = 0.0;             // erfinv(1 - 2 delta)
  // Static obstacles: the boxes handed to prepare(), and per stage 1..N the faces of the free
  // region about the linearisation point (static_constraint.hpp). The QP has
  // static_faces_per_stage rows per stage: the most faces any stage has (0: no rows, no slack).
  int num_static_boxes = 0;
  int static_faces_per_stage = 0;
  StaticFaces static_faces[kMaxHorizon + 1];
  // Velocity / workspace bounds per stage and state row (QpLayout::state_index), absolute. The
  // limits, except where the free response at the measured state already violates them: there
  // the first SQP iteration of the step widens them to it, and they stay so for the step.
  double state_min[kMaxHorizon + 1][kStateRowsPerStage] = {};
  double state_max[kMaxHorizon + 1][kStateRowsPerStage] = {};
};

}  // namespace dodge::plan
