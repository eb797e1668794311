#include "dodge/plan/linearization.hpp"

namespace dodge::plan {

void linearize(const MpcParams& params, Linearization* lin) {
  const int n = lin->num_stages;
  lin->dx_du[0].setZero();
  lin->dx_dx0[0].setIdentity();
  for (int k = 0; k < n; ++k) {
    lin->x[k + 1] = rk4_step_with_sensitivities(lin->x[k], lin->u[k], params.dt_s,
                                                params.rk4_substeps, params.model, &lin->a[k],
                                                &lin->b[k]);
    const int cols = kInputDim * k;  // inputs before stage k
    InputSensitivity& next = lin->dx_du[k + 1];
    if (cols > 0)
      next.leftCols(cols).noalias() = lin->a[k] * lin->dx_du[k].leftCols(cols);
    next.block<kStateDim, kInputDim>(0, cols) = lin->b[k];
    const int rest = kMaxInputVars - cols - kInputDim;
    if (rest > 0) next.rightCols(rest).setZero();
    lin->dx_dx0[k + 1].noalias() = lin->a[k] * lin->dx_dx0[k];
  }
}

void roll_out(const MpcParams& params, int num_stages, const InputVector* u, StateVector* x) {
  for (int k = 0; k < num_stages; ++k)
    x[k + 1] = rk4_step(x[k], u[k], params.dt_s, params.rk4_substeps, params.model);
}

}  // namespace dodge::plan
