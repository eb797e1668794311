#include "dodge/plan/discretization.hpp"

#include <cmath>

namespace dodge::plan {

void bebop_jacobian(const StateVector& x, const BebopModelParams& m, StateJacobian* df_dx,
                    InputJacobian* df_du) {
  const double phi = x[kPhi], theta = x[kTheta], psi = x[kPsi];
  const double c_phi = std::cos(phi), s_phi = std::sin(phi);
  const double t_phi = s_phi / c_phi, t_theta = std::tan(theta), c_theta = std::cos(theta);
  const double c_psi = std::cos(psi), s_psi = std::sin(psi);
  const double sec2_phi = 1.0 / (c_phi * c_phi);
  const double sec2_theta_over_c_phi = 1.0 / (c_theta * c_theta * c_phi);
  // d/dphi of tan(theta)/cos(phi) is tan(theta) sin(phi)/cos^2(phi).
  const double dtt_dphi = t_theta * s_phi * sec2_phi;
  const double tt = t_theta / c_phi;
  const double g = m.gravity;

  StateJacobian& a = *df_dx;
  a.setZero();
  a(kPx, kVx) = 1.0;
  a(kPy, kVy) = 1.0;
  a(kPz, kVz) = 1.0;
  a(kVx, kVx) = -m.k_drag_x;
  a(kVx, kPhi) = g * (c_psi * dtt_dphi + s_psi * sec2_phi);
  a(kVx, kTheta) = g * c_psi * sec2_theta_over_c_phi;
  a(kVx, kPsi) = g * (-s_psi * tt + c_psi * t_phi);
  a(kVy, kVy) = -m.k_drag_y;
  a(kVy, kPhi) = g * (s_psi * dtt_dphi - c_psi * sec2_phi);
  a(kVy, kTheta) = g * s_psi * sec2_theta_over_c_phi;
  a(kVy, kPsi) = g * (c_psi * tt + s_psi * t_phi);
  a(kVz, kVz) = -1.0 / m.tau_vz;
  a(kPhi, kPhi) = -1.0 / m.tau_phi;
  a(kTheta, kTheta) = -1.0 / m.tau_theta;

  InputJacobian& b = *df_du;
  b.setZero();
  b(kVz, kVzCmd) = m.k_vz / m.tau_vz;
  b(kPhi, kPhiCmd) = m.k_phi / m.tau_phi;
  b(kTheta, kThetaCmd) = m.k_theta / m.tau_theta;
  b(kPsi, kPsiRateCmd) = 1.0;
}

StateVector rk4_step(const StateVector& x, const InputVector& u, double dt, int substeps,
                     const BebopModelParams& m) {
  const double h = dt / substeps;
  StateVector xi = x;
  for (int s = 0; s < substeps; ++s) {
    const StateVector k1 = bebop_dynamics<double>(xi, u, m);
    const StateVector k2 = bebop_dynamics<double>(xi + 0.5 * h * k1, u, m);
    const StateVector k3 = bebop_dynamics<double>(xi + 0.5 * h * k2, u, m);
    const StateVector k4 = bebop_dynamics<double>(xi + h * k3, u, m);
    xi += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return xi;
}

StateVector rk4_step_with_sensitivities(const StateVector& x, const InputVector& u, double dt,
                                        int substeps, const BebopModelParams& m,
                                        StateJacobian* a_out, InputJacobian* b_out) {
  const double h = dt / substeps;
  const StateJacobian eye = StateJacobian::Identity();
  StateVector xi = x;
  StateJacobian a = eye;            // d xi / d x
  InputJacobian b = InputJacobian::Zero();  // d xi / d u
  StateJacobian jx;
  InputJacobian ju;
  for (int s = 0; s < substeps; ++s) {
    // Sensitivities of each RK4 stage k_i with respect to the substep's start xi and to u
    // (chain rule through x_i = xi + c_i h k_{i-1}); ju is the same at every point.
    const StateVector k1 = bebop_dynamics<double>(xi, u, m);
    bebop_jacobian(xi, m, &jx, &ju);
    const StateJacobian s1x = jx;
    const InputJacobian s1u = ju;

    const StateVector x2 = xi + 0.5 * h * k1;
    const StateVector k2 = bebop_dynamics<double>(x2, u, m);
    bebop_jacobian(x2, m, &jx, &ju);
    const StateJacobian s2x = jx + 0.5 * h * (jx * s1x);
    const InputJacobian s2u = ju + 0.5 * h * (jx * s1u);

    const StateVector x3 = xi + 0.5 * h * k2;
    const StateVector k3 = bebop_dynamics<double>(x3, u, m);
    bebop_jacobian(x3, m, &jx, &ju);
    const StateJacobian s3x = jx + 0.5 * h * (jx * s2x);
    const InputJacobian s3u = ju + 0.5 * h * (jx * s2u);

    const StateVector x4 = xi + h * k3;
    const StateVector k4 = bebop_dynamics<double>(x4, u, m);
    bebop_jacobian(x4, m, &jx, &ju);
    const StateJacobian s4x = jx + h * (jx * s3x);
    const InputJacobian s4u = ju + h * (jx * s3u);

    xi += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    // Substep map Phi(xi, u): dPhi/dxi = I + h/6 (s1x + 2 s2x + 2 s3x + s4x); chain it.
    const StateJacobian step_x = eye + (h / 6.0) * (s1x + 2.0 * s2x + 2.0 * s3x + s4x);
    const InputJacobian step_u = (h / 6.0) * (s1u + 2.0 * s2u + 2.0 * s3u + s4u);
    b = step_x * b + step_u;
    a = step_x * a;
  }
  *a_out = a;
  *b_out = b;
  return xi;
}

}  // namespace dodge::plan
