#pragma once
// MAV state uncertainty along the last plan (eq. 18): Gamma^{k+1} = F^k Gamma^k F^kT + W^k, with
// F^k the discrete model's state sensitivity at the last plan's (x^k, u^k), computed before the
// QP so the chance constraints see fixed Sigma^k (the paper's choice: no new variables).
#include "dodge/plan/discretization.hpp"
#include "dodge/plan/mpc_params.hpp"

namespace dodge::plan {

// W^k = diag(sigma_p^2 I3, sigma_v^2 I3, sigma_att^2 I3) from the parameters.
StateCovariance process_noise(const MpcParams& params);

// gamma_next = a gamma a^T + w, symmetrised so that round-off never breaks symmetry.
inline StateCovariance propagate_covariance(const StateJacobian& a, const StateCovariance& gamma,
                                            const StateCovariance& w) {
  StateCovariance next = a * gamma * a.transpose() + w;
  return 0.5 * (next + next.transpose());
}

}  // namespace dodge::plan
