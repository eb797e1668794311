#pragma once
// Helpers shared by the MPC tests: obstacles, states and a random generator.
#include <cmath>
#include <random>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/mpc_params.hpp"
#include "dodge/prediction.hpp"

namespace dodge::test {

// An obstacle moving at constant velocity v from p0, predicted over N stages of dt, with an
// isotropic position standard deviation growing from sigma0 by sigma_growth per stage.
inline PredictedObstacle constant_velocity_obstacle(int id, const Vec3& p0, const Vec3& v,
                                                    const Vec3& semi_axes, double yaw,
                                                    int num_stages, double dt,
                                                    double sigma0 = 0.05,
                                                    double sigma_growth = 0.005) {
  PredictedObstacle o;
  o.id = id;
  o.semi_axes = semi_axes;
  o.yaw_w = yaw;
  o.v_w = v;
  o.num_stages = num_stages;
  o.dt_s = dt;
  o.dynamic = v.norm() > 0.0;
  for (int k = 0; k <= num_stages; ++k) {
    o.p_w[k] = p0 + v * (k * dt);
    const double s = sigma0 + sigma_growth * k;
    o.sigma_p_w[k] = Mat3::Identity() * (s * s);
  }
  return o;
}

// Every component finite and within its bound (the MPC's output contract).
inline bool command_within_bounds(const InputVector& u, const BebopLimits& l) {
  return u.allFinite() && std::fabs(u[kPhiCmd]) <= l.max_tilt_rad &&
         std::fabs(u[kThetaCmd]) <= l.max_tilt_rad && std::fabs(u[kVzCmd]) <= l.max_vz_cmd_mps &&
         std::fabs(u[kPsiRateCmd]) <= l.max_yaw_rate_rad_s;
}

// The first input of the MPC's next linearisation: its last plan shifted by the plan's age,
// hover without a plan (CcMpc::prepare, docs/design.md "Warm start"). Call before step().
InputVector next_linearization_u0(const plan::CcMpc& mpc);

// How far the last step's first QP input, before the MPC's output clamp, lies outside the
// input bounds (the worst component; <= 0 inside): lin_u0 (next_linearization_u0 before the
// step) + dU0. The clamp bounds every command by construction; this shows a QP or a condensing
// that breaks the bounds. -inf when it cannot be measured: a fallback step, or more than one SQP
// iteration (the QP's dU is then about the previous iterate).
double unclamped_input_excess(const plan::CcMpc& mpc, const InputVector& lin_u0);
// Its bound in the tests: the QP solves to 1e-9 (QpSettings::primal_tolerance, bounds below 1);
// 1e-6 leaves room for the condensing's round-off and is far below a real breach (0.01 rad).
constexpr double kInputBoundTolerance = 1e-6;

// Hover at p with yaw psi.
inline MavState hover_state(const Vec3& p, double psi = 0.0, double t = 0.0) {
  MavState s;
  s.t_s = t;
  s.x.setZero();
  s.x.segment<3>(kPx) = p;
  s.x[kPsi] = psi;
  s.gamma = StateCovariance::Identity() * 1e-4;
  return s;
}

inline Mat3 random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

// A random SPD matrix with standard deviations in [lo, hi] along random axes.
inline Mat3 random_covariance(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  const Mat3 r = random_rotation(rng);
  const Vec3 s(u(rng), u(rng), u(rng));
  return r * s.cwiseProduct(s).asDiagonal() * r.transpose();
}

// Distance from the MAV centre p to the surface of the ellipsoid (centre, semi-axes, yaw), as
// the paper measures separation; negative inside (then: minus the distance to the surface along
// the nearest axis-scaled direction, a lower bound is enough for the tests).
double distance_to_ellipsoid_surface(const Vec3& p, const Vec3& centre, const Vec3& semi_axes,
                                     double yaw);

// A MAV flying forward at 1.5 m, a goal 5-8 m ahead and one or two walkers (a person-sized
// ellipsoid at z 0.85 and a smaller one at 1.5 m) moving across its path: the random scenarios
// of the Ipopt cross-check and the line-search tests.
struct AvoidanceScenario {
  MavState state;
  Goal goal;
  PredictedObstacleList obstacles;
};
AvoidanceScenario random_avoidance_scenario(std::mt19937_64& rng, const plan::MpcParams& params);

}  // namespace dodge::test
