#include "dodge/plan/uncertainty.hpp"

namespace dodge::plan {

StateCovariance process_noise(const MpcParams& params) {
  StateCovariance w = StateCovariance::Zero();
  const double vp = params.process_noise_p_m * params.process_noise_p_m;
  const double vv = params.process_noise_v_mps * params.process_noise_v_mps;
  const double va = params.process_noise_att_rad * params.process_noise_att_rad;
  for (int i = 0; i < 3; ++i) {
    w(kPx + i, kPx + i) = vp;
    w(kVx + i, kVx + i) = vv;
    w(kPhi + i, kPhi + i) = va;
  }
  return w;
}

}  // namespace dodge::plan
