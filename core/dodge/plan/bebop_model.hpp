#pragma once
// The Bebop 2 model of docs/design.md "Bebop model" (Zhu & Alonso-Mora 2019 identification): continuous-time
// dynamics x' = f(x, u) with x = [p v phi theta psi], u = [phi_c theta_c vz_c psi_rate_c].
// Shared, as equations only, by the MPC's discretisation and the simulator's plant.
// Templated on the scalar so forward-mode automatic differentiation can run through it.
#include <Eigen/Core>
#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/param/table.hpp"
#include "dodge/types.hpp"

namespace dodge {

// The tilt limit is configurable up to 30 deg; the tolerance admits deg_to_rad(30.0) computed
// another way.
inline constexpr double kMaxTiltLimitRad = deg_to_rad(30.0) + 1e-12;

// The identified model's constants, declared in bebop_model_params.def.
struct BebopModelParams {
#include "dodge/param/fields.inc"
#include "dodge/plan/bebop_model_params.def"
#include "dodge/param/undef.inc"
};

// Command and state limits (docs/design.md "Bounds"), declared in bebop_limits.def.
struct BebopLimits {
#include "dodge/param/fields.inc"
#include "dodge/plan/bebop_limits.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, BebopModelParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/bebop_model_params.def"
#include "dodge/param/undef.inc"
}

template <class V, class P> param::IfParams<P, BebopLimits> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/plan/bebop_limits.def"
#include "dodge/param/undef.inc"
}

// x' = f(x, u).
template <typename Scalar>
Eigen::Matrix<Scalar, kStateDim, 1> bebop_dynamics(const Eigen::Matrix<Scalar, kStateDim, 1>& x,
                                                   const Eigen::Matrix<Scalar, kInputDim, 1>& u,
                                                   const BebopModelParams& m) {
  using std::cos;
  using std::sin;
  using std::tan;
  const Scalar phi = x[kPhi], theta = x[kTheta], psi = x[kPsi];
  const Scalar tan_theta_over_cos_phi = tan(theta) / cos(phi);
  const Scalar tan_phi = tan(phi);
  const Scalar c_psi = cos(psi), s_psi = sin(psi);
  Eigen::Matrix<Scalar, kStateDim, 1> dx;
  dx[kPx] = x[kVx];
  dx[kPy] = x[kVy];
  dx[kPz] = x[kVz];
  dx[kVx] = m.gravity * (c_psi * tan_theta_over_cos_phi + s_psi * tan_phi) - m.k_drag_x * x[kVx];
  dx[kVy] = m.gravity * (s_psi * tan_theta_over_cos_phi - c_psi * tan_phi) - m.k_drag_y * x[kVy];
  dx[kVz] = (m.k_vz * u[kVzCmd] - x[kVz]) / m.tau_vz;
  dx[kPhi] = (m.k_phi * u[kPhiCmd] - phi) / m.tau_phi;
  dx[kTheta] = (m.k_theta * u[kThetaCmd] - theta) / m.tau_theta;
  dx[kPsi] = u[kPsiRateCmd];
  return dx;
}

}  // namespace dodge
