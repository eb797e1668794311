#include "dodge/track/predictor.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "dodge/track/kalman.hpp"
#include "dodge/track/manoeuvre.hpp"

namespace dodge {

Mat3 velocity_bound_transform(const Mat3& sigma_v, double max_sigma_v) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(sigma_v);
  if (eig.info() != Eigen::Success) return Mat3::Identity();
  const double max_var = max_sigma_v * max_sigma_v;
  Vec3 scale;
  for (int i = 0; i < 3; ++i) {
    const double lambda = eig.eigenvalues()(i);
    scale(i) = lambda > max_var ? std::sqrt(max_var / lambda) : 1.0;
  }
  if (scale == Vec3::Ones()) return Mat3::Identity();  // bit-exact when nothing is bounded
  return eig.eigenvectors() * scale.asDiagonal() * eig.eigenvectors().transpose();
}

void add_unseen_acceleration(const Track& track, double t0_s, const TrackerParams& params,
                             double sigma_accel_xy, TrackCovariance& P) {
  if (track.status != TrackStatus::Coasting) return;
  const double extra = params.coast_sigma_accel_xy_mps2 * params.coast_sigma_accel_xy_mps2 -
                       sigma_accel_xy * sigma_accel_xy;
  const double tau = t0_s - track.last_matched_t_s;
  if (!(extra > 0.0) || !(tau > 0.0)) return;
  // White acceleration from the last match on: Q(a) propagated plus Q(b) is Q(a + b), so this
  // is the filter's covariance had it coasted with the coasting density (process_noise).
  const double tau2 = tau * tau;
  for (int axis = 0; axis < 2; ++axis) {
    const int ip = kTrackP + axis, iv = kTrackV + axis;
    P(ip, ip) += extra * tau2 * tau / 3.0;
    P(ip, iv) += extra * tau2 / 2.0;
    P(iv, ip) += extra * tau2 / 2.0;
    P(iv, iv) += extra * tau;
  }
}

Status predict_obstacle(const Track& track, double t0_s, int num_stages, double dt_s,
                        const TrackerParams& params, PredictedObstacle& out) {
  if (!std::isfinite(t0_s) || num_stages < 1 || num_stages > kMaxHorizon ||
      !std::isfinite(dt_s) || !(dt_s > 0.0))
    return Status::InvalidInput;

  TrackVector x = track.x;
  TrackCovariance P = track.P;
  const double lead = t0_s - track.t_s;
  // The track's own motion model: a manoeuvring track is predicted with the manoeuvre noise,
  // as the tracker predicts it (manoeuvre.hpp; the same as the default when detection is off).
  const double sigma_accel_xy = sigma_accel_xy_of(track, params);
  if (lead > 0.0) {
    kalman_predict(lead, params, sigma_accel_xy, x, P);
  } else {
    x.segment<3>(kTrackP) += lead * x.segment<3>(kTrackV);  // MPC slightly behind the frame
  }
  add_unseen_acceleration(track, t0_s, params, sigma_accel_xy, P);

  // Bound Σ_v (§IV-B) by a congruence on the v rows/columns of the joint covariance.
  const Mat3 t = velocity_bound_transform(P.block<3, 3>(kTrackV, kTrackV), params.max_sigma_v_mps);
  const Mat3 sigma_p = P.block<3, 3>(kTrackP, kTrackP);
  const Mat3 sigma_pv = P.block<3, 3>(kTrackP, kTrackV) * t.transpose();
  const Mat3 sigma_v = t * P.block<3, 3>(kTrackV, kTrackV) * t.transpose();

  const Vec3 v = x.segment<3>(kTrackV);
  out.id = track.id;
  out.dynamic = track.motion == MotionLabel::Dynamic;
  out.coasting = track.status == TrackStatus::Coasting;
  out.last_matched_t_s = track.last_matched_t_s;
  out.v_w = v;
  out.num_stages = num_stages;
  out.dt_s = dt_s;
  out.t0_s = t0_s;
  out.yaw_w = track.yaw_w;
  for (int i = 0; i < 3; ++i) {
    const double side = x(kTrackS + i) > params.min_size_m ? x(kTrackS + i) : params.min_size_m;
    out.semi_axes(i) = 0.5 * std::sqrt(3.0) * side;  // eq. 9
  }

  out.p_w[0] = x.segment<3>(kTrackP);
  out.sigma_p_w[0] = sigma_p;
  const double dt2 = dt_s * dt_s;
  for (int k = 0; k < num_stages; ++k) {
    out.p_w[k + 1] = out.p_w[k] + v * dt_s;  // eq. 8, first line
    if (params.prediction_covariance == PredictionCovariance::PaperEq8) {
      out.sigma_p_w[k + 1] = out.sigma_p_w[k] + sigma_v * dt2;  // eq. 8 with erratum 2
    } else {
      const double tau = (k + 1) * dt_s;
      const TrackCovariance q = process_noise(tau, params, sigma_accel_xy);
      out.sigma_p_w[k + 1] = sigma_p + tau * (sigma_pv + sigma_pv.transpose()) +
                             tau * tau * sigma_v + q.block<3, 3>(kTrackP, kTrackP);
    }
  }
  for (int k = num_stages + 1; k <= kMaxHorizon; ++k) {  // unused stages: defined, not garbage
    out.p_w[k] = out.p_w[num_stages];
    out.sigma_p_w[k] = out.sigma_p_w[num_stages];
  }
  return Status::Ok;
}

}  // namespace dodge
