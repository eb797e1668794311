#include "dodge/track/tracker_params.hpp"

#include <cmath>

#include "dodge/capacity.hpp"

namespace dodge {

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
bool non_negative(double x) { return std::isfinite(x) && x >= 0.0; }
}  // namespace

Status validate(const TrackerParams& p) {
  const bool ok_values =
      positive(p.sigma_accel_xy_mps2) && positive(p.sigma_accel_z_mps2) &&
      non_negative(p.sigma_size_rate_mps) && positive(p.initial_sigma_v_xy_mps) &&
      positive(p.initial_sigma_v_z_mps) && positive(p.gate_chi2) &&
      non_negative(p.cut_box_size_sigma_m) &&
      non_negative(p.cut_box_nominal_width_m) && non_negative(p.cut_birth_width_m) && non_negative(p.cut_birth_thickness_m) &&
      non_negative(p.far_cut_range_sigma_m) && non_negative(p.far_cut_vertical_sigma_m) &&
      non_negative(p.cut_box_shift_min_depth_m) &&
      non_negative(p.cut_birth_height_m) && positive(p.max_coast_s) &&
      positive(p.max_coast_in_fov_s) && positive(p.fov_max_range_m) &&
      non_negative(p.fov_min_range_m) && p.fov_min_range_m < p.fov_max_range_m &&
      non_negative(p.fov_margin_px) && non_negative(p.dynamic_speed_off_mps) &&
      positive(p.dynamic_speed_on_mps) && p.dynamic_speed_off_mps < p.dynamic_speed_on_mps &&
      positive(p.max_sigma_v_mps) && positive(p.min_size_m) &&
      non_negative(p.manoeuvre_sigma_accel_xy_mps2) && positive(p.manoeuvre_nis_on) &&
      non_negative(p.manoeuvre_nis_off) && p.manoeuvre_nis_off < p.manoeuvre_nis_on &&
      positive(p.manoeuvre_nis_time_s) && non_negative(p.manoeuvre_sigma_v_mps) &&
      non_negative(p.coast_sigma_accel_xy_mps2) && non_negative(p.max_coast_near_s) &&
      non_negative(p.coast_near_range_m);
  if (!ok_values) return Status::InvalidInput;
  if (p.confirm_window < 1 || p.confirm_window > 32) return Status::InvalidInput;
  if (p.confirm_hits < 1 || p.confirm_hits > p.confirm_window) return Status::InvalidInput;
  if (p.reacquire_hits < 1 || p.reacquire_hits > 32) return Status::InvalidInput;
  if (p.prediction_covariance != PredictionCovariance::PaperEq8 &&
      p.prediction_covariance != PredictionCovariance::ExactKalman)
    return Status::InvalidInput;
  if (p.num_relevant < 1 || p.num_relevant > kMaxMpcObstacles) return Status::InvalidInput;
  return Status::Ok;
}

}  // namespace dodge
