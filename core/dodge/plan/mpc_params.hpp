#pragma once
// Sizes and parameters of the chance-constrained MPC (paper §IV;
// docs/design.md "MPC formulation"). Defaults follow the paper's setup (N = 25, dt = 60 ms,
// r = 0.4 m, delta = 0.03, 87 x 58 deg FOV with 5 m range) and Zhu & Alonso-Mora's Bebop tuning
// where the paper is silent.
#include "dodge/capacity.hpp"
#include "dodge/math/angles.hpp"
#include "dodge/param/table.hpp"
#include "dodge/plan/bebop_model.hpp"
#include "dodge/plan/mpc_dims.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

// RK4 steps per stage at most (rk4_substeps).
inline constexpr int kMaxRk4Substeps = 16;

// Each struct below is declared in its table, plan/<table>.def (name, default, unit, range,
// purpose; docs/parameters.md lists them).
// Cost weights: every cost term is a weighted square of a residual, J = w r^2.
struct MpcWeights {
#include "dodge/param/fields.inc"
#include "dodge/plan/mpc_weights.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, MpcWeights> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/mpc_weights.def"
#include "dodge/param/undef.inc"
}

// The camera's field of view for eq. 16, in the body frame (x optical axis).
struct FovParams {
#include "dodge/param/fields.inc"
#include "dodge/plan/mpc_fov.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, FovParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/mpc_fov.def"
#include "dodge/param/undef.inc"
}

// An axis-aligned workspace box in W (a room or corridor); an infinite side is no wall.
struct WorkspaceBox {
#include "dodge/param/fields.inc"
#include "dodge/plan/mpc_workspace.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, WorkspaceBox> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/mpc_workspace.def"
#include "dodge/param/undef.inc"
}

// Braking feasibility toward dynamic obstacles (braking_constraint.hpp). Off by default (a
// braking row the MAV cannot meet makes it swerve hard); a user whose obstacles' predictions
// are poor (sharp turns in view) would turn it on.
struct BrakingParams {
#include "dodge/param/fields.inc"
#include "dodge/plan/mpc_braking.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, BrakingParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/mpc_braking.def"
#include "dodge/param/undef.inc"
}

// Which MAV position covariance a static face's chance term takes at stage k.
enum class StaticFaceUncertainty : unsigned char {
  Off = 0,     // none: the faces keep the radius and margin only
  // Sigma_0, the estimate's covariance now, at every stage: a mapped wall and the MAV share the
  // pose estimate, and the estimate's error is what lies between them. The disturbance that
  // Sigma_k adds over the horizon (eq. 18) is corrected by the next plans against a wall that
  // does not move; at the horizon's end it would close a 1.2 m door to the 0.8 m MAV.
  Current,
  Propagated,  // Sigma_k of eq. 18, as the moving obstacles' chance rows
};

inline constexpr param::EnumName<StaticFaceUncertainty> kStaticFaceUncertaintyNames[] = {
    {"off", StaticFaceUncertainty::Off},
    {"current", StaticFaceUncertainty::Current},
    {"propagated", StaticFaceUncertainty::Propagated},
};

// Static obstacles (static_obstacle.hpp): the separating half-spaces of static_constraint.hpp.
struct StaticObstacleParams {
#include "dodge/param/fields.inc"
#include "dodge/plan/mpc_static_obstacles.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, StaticObstacleParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/mpc_static_obstacles.def"
#include "dodge/param/undef.inc"
}

// The MPC's parameters; the sections are the structs above and bebop_model.hpp's.
struct MpcParams {
#include "dodge/param/fields.inc"
#include "dodge/plan/mpc_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, MpcParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/mpc_params.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range (the sections' too) and min_w < max_w,
// yaw_look_at_near_m <= yaw_look_at_far_m; else InvalidInput.
Status validate(const MpcParams& params);

}  // namespace dodge::plan
