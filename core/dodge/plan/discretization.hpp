#pragma once
// Discretisation of the Bebop model (eq. 10's f): RK4 over one stage dt with the exact
// sensitivities A = dx+/dx, B = dx+/du of the RK4 map (the hand-derived Jacobian of
// bebop_dynamics propagated through the four RK4 stages and the substeps).
#include <Eigen/Core>

#include "dodge/plan/bebop_model.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

using StateJacobian = Eigen::Matrix<double, kStateDim, kStateDim>;  // A, d f / d x
using InputJacobian = Eigen::Matrix<double, kStateDim, kInputDim>;  // B, d f / d u

// Jacobians of the continuous model x' = f(x, u) at (x, u).
void bebop_jacobian(const StateVector& x, const BebopModelParams& m, StateJacobian* df_dx,
                    InputJacobian* df_du);

// x+ = RK4 over dt in `substeps` equal steps (the MPC's discrete model).
StateVector rk4_step(const StateVector& x, const InputVector& u, double dt, int substeps,
                     const BebopModelParams& m);

// The same map with its exact sensitivities A = dx+/dx and B = dx+/du.
StateVector rk4_step_with_sensitivities(const StateVector& x, const InputVector& u, double dt,
                                        int substeps, const BebopModelParams& m,
                                        StateJacobian* a, InputJacobian* b);

}  // namespace dodge::plan
