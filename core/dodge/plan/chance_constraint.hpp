#pragma once
// The collision chance constraint of eq. 12 in the corrected form of erratum 3 (docs/design.md).
// Work in the space where the inflated ellipsoid is the unit sphere:
//   q = Omega^{1/2} (p - p_o),  n = q / |q|,  Sigma_q = Omega^{1/2} (Sigma + Sigma_o) Omega^{1/2},
//   g(p) = |q| - 1 - c sqrt(2 n^T Sigma_q n) >= 0,  c = erfinv(1 - 2 delta).
// On g = 0 the probability that p (MAV) and p_o (obstacle) collide is at most delta: the
// half-space n^T q <= 1 contains the unit sphere.
#include "dodge/types.hpp"

namespace dodge::plan {

// Omega^{1/2} = R diag(1/(a+r), 1/(b+r), 1/(c+r)) R^T with R = Rz(yaw) taking the ellipsoid's
// axes into W (the a axis is R e_x, as in PredictedObstacle).
Mat3 ellipsoid_sqrt_shape(const Vec3& semi_axes, double yaw_w, double mav_radius);

struct ChanceConstraintValue {
  double g = 0.0;          // the constraint value; >= 0 is safe
  Vec3 gradient = Vec3::Zero();  // dg/dp, exact (the square-root term's direction included)
  double q_norm = 0.0;     // |q|: < 1 means p is inside the inflated ellipsoid
};

// Evaluates g and dg/dp at the MAV position p. sqrt_shape from ellipsoid_sqrt_shape; sigma_sum =
// Sigma (MAV position) + Sigma_o (obstacle position); c = erfinv(1 - 2 delta). Where p is at the
// centre (|q| below 1e-9) the direction n is undefined: the world x axis is used.
ChanceConstraintValue evaluate_chance_constraint(const Vec3& p, const Vec3& p_obstacle,
                                                 const Mat3& sqrt_shape, const Mat3& sigma_sum,
                                                 double c);

}  // namespace dodge::plan
