// The braking-feasibility row of braking_constraint.hpp: its analytic values, its gate, that the
// model can brake within the distance it assumes, and that the MPC stops planning a full-speed
// pass into a gap a walker is closing.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "dodge/plan/braking_constraint.hpp"
#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/condensing.hpp"
#include "dodge/plan/discretization.hpp"
#include "plan_test_support.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
constexpr double kR = 0.4;  // MAV radius
const Vec3 kSphere(0.4, 0.4, 0.4);
}  // namespace

TEST_CASE("braking row: distance, closing speed and stopping distance of a head-on approach",
          "[plan]") {
  const BrakingParams bp;
  const double a = 1.5;
  const Mat3 s = ellipsoid_sqrt_shape(kSphere, 0.3, kR);  // a sphere of radius 0.8
  const Vec3 po(5.0, 1.0, 1.0);
  const Vec3 vo(-1.0, 0.0, 0.0);  // walking toward the MAV
  const Vec3 p = po - Vec3(3.0, 0.0, 0.0);
  const Vec3 v(2.0, 0.0, 0.0);
  const BrakingConstraintValue b = evaluate_braking_constraint(p, v, po, vo, s, bp, a);
  REQUIRE(b.distance_m == Approx(3.0 - 0.8).epsilon(1e-12));
  REQUIRE(b.closing_mps == Approx(3.0).epsilon(1e-12));
  REQUIRE(b.gate == 1.0);
  REQUIRE(b.h == Approx(2.2 - bp.reaction_time_s * 3.0 - 9.0 / (2.0 * a)).epsilon(1e-12));
  // dh/dp points away from the obstacle; dh/dv = (t_r + c/a) times the same direction.
  REQUIRE(b.gradient_p.isApprox(-Vec3::UnitX(), 1e-12));
  REQUIRE(b.gradient_v.isApprox(-(bp.reaction_time_s + 3.0 / a) * Vec3::UnitX(), 1e-12));
  SECTION("the gradient is exact along the approach line (where e does not turn)") {
    const double eps = 1e-6;
    const Vec3 dv = Vec3::UnitX() * eps;
    const double fd = (evaluate_braking_constraint(p, v + dv, po, vo, s, bp, a).h -
                       evaluate_braking_constraint(p, v - dv, po, vo, s, bp, a).h) / (2 * eps);
    REQUIRE(fd == Approx(b.gradient_v.x()).epsilon(1e-6));
    const Vec3 dp = Vec3::UnitX() * eps;
    const double fp = (evaluate_braking_constraint(p + dp, v, po, vo, s, bp, a).h -
                       evaluate_braking_constraint(p - dp, v, po, vo, s, bp, a).h) / (2 * eps);
    REQUIRE(fp == Approx(b.gradient_p.x()).epsilon(1e-6));
  }
}

TEST_CASE("braking row: no braking term when receding or when the relative line misses wide",
          "[plan]") {
  const BrakingParams bp;  // gate_miss_q 1.5: 1.2 m for the sphere of radius 0.8
  const Mat3 s = ellipsoid_sqrt_shape(kSphere, 0.0, kR);
  const Vec3 po(5.0, 0.0, 1.0);
  const Vec3 p(0.0, 0.0, 1.0);
  SECTION("receding") {
    const BrakingConstraintValue b =
        evaluate_braking_constraint(p, Vec3(-1.0, 0.0, 0.0), po, Vec3::Zero(), s, bp, 1.5);
    REQUIRE(b.gate == 0.0);
    REQUIRE(b.h == Approx(b.distance_m).epsilon(1e-12));
  }
  SECTION("passing at 1.3 m lateral offset (miss 1.625 radii)") {
    const Vec3 pl(0.0, 1.3, 1.0);
    const BrakingConstraintValue b =
        evaluate_braking_constraint(pl, Vec3(2.4, 0.0, 0.0), po, Vec3(-1.0, 0.0, 0.0), s, bp, 1.5);
    REQUIRE(b.closing_mps > 0.0);
    REQUIRE(b.gate == 0.0);
  }
  SECTION("the gate falls linearly from a miss of 1 radius to gate_miss_q radii") {
    const Vec3 pl(0.0, 1.0, 1.0);  // miss 1.25 radii: half way
    const BrakingConstraintValue b =
        evaluate_braking_constraint(pl, Vec3(2.0, 0.0, 0.0), po, Vec3::Zero(), s, bp, 1.5);
    REQUIRE(b.gate == Approx(0.5).epsilon(1e-12));
  }
}

TEST_CASE("the Bebop model stops within the row's stopping distance from any speed", "[plan]") {
  // From level flight at v0, full nose-up from t = 0: the distance flown until vx <= 0 is at
  // most t_r v0 + v0^2 / (2 a), the braking row's assumption (a from the tilt limit).
  const MpcParams params;
  const double a = braking_deceleration(params);
  const double tr = params.braking.reaction_time_s;
  for (double v0 : {0.5, 1.0, 1.5, 2.4, 3.0}) {
    StateVector x = StateVector::Zero();
    x[kVx] = v0;
    InputVector brake = InputVector::Zero();
    brake[kThetaCmd] = -params.limits.max_tilt_rad;
    int steps = 0;
    while (x[kVx] > 0.0 && steps < 1000) {
      x = rk4_step(x, brake, 0.01, 2, params.model);
      ++steps;
    }
    REQUIRE(x[kVx] <= 0.0);
    CAPTURE(v0, x[kPx]);
    REQUIRE(x[kPx] <= tr * v0 + v0 * v0 / (2.0 * a));
  }
}

// The MPC with its braking rows: only in a build that has them (mpc_dims.hpp).
#if DODGE_MPC_BRAKING_ROWS
TEST_CASE("the MPC closes in on a walker no faster than it can brake", "[plan]") {
  // A corridor too narrow to pass (workspace |y| <= 0.8 m): the MAV cruises at 2.2 m/s toward a
  // walker 7 m ahead who walks toward it at 1 m/s. The chance rows alone take the prediction as
  // exact and keep it apart only at the predicted positions: the MAV closes in at speed and
  // brakes late, through states from which it could not stop if the walker did something
  // else. With the braking rows every flown state stays braking-feasible (up to the RTI's
  // one-step lag and the linearisation). Closed loop on the model, 2.4 s.
  MpcParams params;
  params.limits.max_vxy_mps = 2.4;
  params.workspace.min_w.y() = -0.8;
  params.workspace.max_w.y() = 0.8;
  const Vec3 axes(0.35, 0.35, 0.9);
  const Mat3 shape = ellipsoid_sqrt_shape(axes, 0.0, params.mav_radius_m);
  const Vec3 walker0(7.0, 0.0, 0.9), walker_v(-1.0, 0.0, 0.0);
  Goal goal;
  goal.p_w = Vec3(20.0, 0.0, 1.2);
  struct Flight {
    double min_h = INFINITY;  // the braking row at the flown state (stage 0), gate included
    double closing_at_min = 0.0;
    double min_distance = INFINITY;
  };
  auto fly = [&](bool braking) {
    MpcParams p = params;
    p.braking.enabled = braking;
    auto mpc = std::make_unique<CcMpc>(p);
    MavState s = test::hover_state(Vec3(0.0, 0.0, 1.2));
    s.x[kVx] = 2.2;
    s.x[kTheta] = std::atan(p.model.k_drag_x * 2.2 / p.model.gravity);  // cruise pitch
    Flight f;
    for (int i = 0; i < 40; ++i) {
      s.t_s = i * p.dt_s;
      const Vec3 po = walker0 + walker_v * s.t_s;
      PredictedObstacleList obs;
      obs.push_back(
          test::constant_velocity_obstacle(3, po, walker_v, axes, 0.0, p.num_stages, p.dt_s));
      InputVector u;
      REQUIRE(mpc->step(s, goal, obs, &u) == Status::Ok);
      const BrakingConstraintValue b =
          evaluate_braking_constraint(s.x.segment<3>(kPx), s.x.segment<3>(kVx), po, walker_v,
                                      shape, p.braking, braking_deceleration(p));
      if (std::getenv("BRAKE_DEBUG"))
        std::printf("%d t %.2f p %.2f %.2f %.2f v %.2f %.2f d %.2f c %.2f gate %.2f h %.3f\n",
                    braking, s.t_s, s.x[kPx], s.x[kPy], s.x[kPz], s.x[kVx], s.x[kVy],
                    b.distance_m, b.closing_mps, b.gate, b.h);
      if (b.h < f.min_h) {
        f.min_h = b.h;
        f.closing_at_min = b.closing_mps;
      }
      f.min_distance = std::fmin(f.min_distance, b.distance_m);
      s.x = rk4_step(s.x, u, p.dt_s, 6, p.model);
    }
    return f;
  };
  const Flight without = fly(false);
  const Flight with = fly(true);
  CAPTURE(without.min_h, without.closing_at_min, with.min_h, with.closing_at_min,
          without.min_distance, with.min_distance);
  REQUIRE(without.min_h < -0.3);
  REQUIRE(with.min_h > -0.1);
  REQUIRE(with.min_distance > 0.0);
}

TEST_CASE("the braking rows cost one slack per obstacle and one row per obstacle and stage",
          "[plan]") {
  MpcParams p;
  const int n = p.num_stages;
  const QpLayout off = make_layout(p, n, 2, 0);
  p.braking.enabled = true;
  const QpLayout on = make_layout(p, n, 2, 0);
  REQUIRE(off.num_braking == 0);
  REQUIRE(on.num_braking == 2);
  REQUIRE(on.num_vars == off.num_vars + 2);
  REQUIRE(on.num_rows == off.num_rows + 2 * n);
  REQUIRE(on.fov_row == on.braking_row + 2 * n);
  REQUIRE(on.num_slacks() == 2 + 1 + 2);
}
#endif  // DODGE_MPC_BRAKING_ROWS
