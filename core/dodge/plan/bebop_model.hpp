#pragma once
// The Bebop 2 model of docs/design.md "Bebop model" (Zhu & Alonso-Mora 2019 identification): continuous-time
// dynamics x' = f(x, u) with x = [p v phi theta psi], u = [phi_c theta_c vz_c psi_rate_c].
// Shared, as equations only, by the MPC's discretisation and the simulator's plant.
// Templated on the scalar so forward-mode automatic differentiation can run through it.
#include <Eigen/Core>
#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct BebopModelParams {
  double gravity = 9.81;
  double k_drag_x = 0.25;  // kDx, 1/s
  double k_drag_y = 0.33;  // kDy, 1/s
  double k_vz = 1.2270;    // vertical-speed command gain
  double tau_vz = 0.3367;  // s
  double k_phi = 1.1260;   // roll command gain
  double tau_phi = 0.2368; // s
  double k_theta = 1.1075; // pitch command gain
  double tau_theta = 0.2318;  // s
};

// Command and state limits (docs/design.md "Bounds"). The tilt limit is configurable up to 30 deg.
struct BebopLimits {
  double max_tilt_rad = deg_to_rad(12.0);        // |phi_c|, |theta_c|
  double max_vz_cmd_mps = 1.0;                   // |vz_c|
  double max_yaw_rate_rad_s = deg_to_rad(90.0);  // |psi_rate_c|
  double max_vxy_mps = 3.0;                      // |(vx, vy)| (speed_polygon.hpp)
  double max_vz_mps = 1.0;                       // |vz|
};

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
