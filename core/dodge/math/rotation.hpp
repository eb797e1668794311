#pragma once
// Z-Y-X (yaw-pitch-roll) Euler angles <-> quaternions and rotation matrices, in the frames of
// docs/design.md "Conventions": R_WB = Rz(psi) Ry(theta) Rx(phi). phi > 0: right side down; theta > 0: nose down;
// psi > 0: counter-clockwise seen from above.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dodge {

struct EulerZyx {
  double roll = 0.0;   // phi
  double pitch = 0.0;  // theta, in [-pi/2, pi/2]
  double yaw = 0.0;    // psi, in (-pi, pi]
};

Eigen::Quaterniond quaternion_from_euler(const EulerZyx& e);
Eigen::Matrix3d rotation_from_euler(const EulerZyx& e);
// Euler angles of a unit quaternion. At gimbal lock (|pitch| = 90 deg) roll is set to 0 and the
// whole rotation about z is put in yaw.
EulerZyx euler_from_quaternion(const Eigen::Quaterniond& q);
EulerZyx euler_from_rotation(const Eigen::Matrix3d& r_wb);

// |‖q‖ - 1| <= tol and all components finite.
bool is_unit_quaternion(const Eigen::Quaterniond& q, double tol = 1e-6);

}  // namespace dodge
