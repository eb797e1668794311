#include "dodge/track/manoeuvre.hpp"

#include <cmath>

namespace dodge {

bool manoeuvre_book(double d2_xy, double dt_s, const TrackerParams& params, Track& t) {
  if (!(params.manoeuvre_sigma_accel_xy_mps2 > 0.0)) return false;
  const double keep = std::exp(-dt_s / params.manoeuvre_nis_time_s);
  t.nis_xy_avg = keep * t.nis_xy_avg + (1.0 - keep) * d2_xy;
  if (!t.manoeuvring && t.nis_xy_avg > params.manoeuvre_nis_on) {
    t.manoeuvring = true;
    return true;
  }
  if (t.manoeuvring && t.nis_xy_avg < params.manoeuvre_nis_off) t.manoeuvring = false;
  return false;
}

void inflate_for_manoeuvre(const TrackerParams& params, TrackCovariance& P) {
  const double s2 = params.manoeuvre_sigma_v_mps * params.manoeuvre_sigma_v_mps;
  P(kTrackV + 0, kTrackV + 0) += s2;
  P(kTrackV + 1, kTrackV + 1) += s2;
}

double sigma_accel_xy_of(const Track& t, const TrackerParams& params) {
  return t.manoeuvring && params.manoeuvre_sigma_accel_xy_mps2 > 0.0
             ? params.manoeuvre_sigma_accel_xy_mps2
             : params.sigma_accel_xy_mps2;
}

}  // namespace dodge
