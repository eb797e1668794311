#include "dodge/track/kalman.hpp"

#include <cmath>

namespace dodge {

MeasurementVector measurement_of(const Detection& d) {
  MeasurementVector z;
  z << d.p_w, d.size_w;
  return z;
}

MeasurementCovariance measurement_covariance_of(const Detection& d, const TrackerParams& params) {
  MeasurementCovariance r = MeasurementCovariance::Zero();
  r.block<3, 3>(0, 0) = d.sigma_p_w;
  r.block<3, 3>(3, 3) = d.sigma_s;
  if (d.cut.any()) {
    const double extra = params.cut_box_size_sigma_m * params.cut_box_size_sigma_m;
    for (int i = 3; i < 6; ++i) r(i, i) += extra;
  }
  if (d.cut.range_far && !d.cut.range_near && params.far_cut_vertical_sigma_m > 0.0) {
    // The visible cap's middle moves with the tilt of the depth plane that cuts it.
    r(2, 2) += params.far_cut_vertical_sigma_m * params.far_cut_vertical_sigma_m;
  }
  return r;
}

int side_cut_of(const BoxCut& cut) { return cut.left == cut.right ? 0 : (cut.left ? 1 : -1); }

void bound_cut_sizes(const Detection& d, const TrackerParams& params, const TrackVector& x,
                     MeasurementVector& z) {
  if (params.far_cut_model && d.cut.range_far && !d.cut.range_near) {
    // rho_b (eq. 2) is the far limit, not the silhouette; rho_t is the obstacle's own front.
    const double visible_l = z(3);
    const double l = std::fmax(visible_l, x(kTrackS + 0));
    z(3) = l;
    // From the visible slab's middle to rho_t + l/2, along the box's l axis (the horizontal
    // line of sight, yaw_w; eq. 2's range axis).
    const double shift = 0.5 * (l - visible_l);
    z(0) += shift * std::cos(d.yaw_w);
    z(1) += shift * std::sin(d.yaw_w);
  }
  if (side_cut_of(d.cut) != 0) z(4) = std::fmax(z(4), x(kTrackS + 1));
  const bool top = d.cut.top, bottom = d.cut.bottom;
  if (top == bottom) return;  // neither, or taller than the image: no own edge
  const double visible_h = z(5);
  const double h = std::fmax(visible_h, x(kTrackS + 2));
  z(5) = h;
  // Bottom cut: the top edge z + h_visible/2 is the obstacle's; top cut: the bottom edge.
  z(2) += (bottom ? -0.5 : 0.5) * (h - visible_h);
}

void bound_cut_birth(const Detection& d, const TrackerParams& params, MeasurementVector& z) {
  TrackVector prior = TrackVector::Zero();
  prior(kTrackS + 0) = params.cut_birth_thickness_m;
  prior(kTrackS + 1) = params.cut_birth_width_m;
  prior(kTrackS + 2) = params.cut_birth_height_m;
  bound_cut_sizes(d, params, prior, z);
  // Born where the updates will measure it, or the first update is a jump taken as velocity.
  measure_side_cut_inner_edge(d, params, prior, z);
}

TrackCovariance process_noise(double dt, const TrackerParams& params) {
  return process_noise(dt, params, params.sigma_accel_xy_mps2);
}

TrackCovariance process_noise(double dt, const TrackerParams& params, double sigma_accel_xy) {
  TrackCovariance q = TrackCovariance::Zero();
  const double dt2 = dt * dt;
  const double dt3 = dt2 * dt;
  for (int axis = 0; axis < 3; ++axis) {
    const double sa = axis < 2 ? sigma_accel_xy : params.sigma_accel_z_mps2;
    const double qa = sa * sa;
    const int ip = kTrackP + axis;
    const int iv = kTrackV + axis;
    q(ip, ip) = qa * dt3 / 3.0;
    q(ip, iv) = qa * dt2 / 2.0;
    q(iv, ip) = qa * dt2 / 2.0;
    q(iv, iv) = qa * dt;
    const int is = kTrackS + axis;
    q(is, is) = params.sigma_size_rate_mps * params.sigma_size_rate_mps * dt;
  }
  return q;
}

void kalman_predict(double dt, const TrackerParams& params, TrackVector& x, TrackCovariance& P) {
  kalman_predict(dt, params, params.sigma_accel_xy_mps2, x, P);
}

void kalman_predict(double dt, const TrackerParams& params, double sigma_accel_xy, TrackVector& x,
                    TrackCovariance& P) {
  if (dt == 0.0) return;  // a repeated time changes nothing (and keeps P bit-identical)
  x.segment<3>(kTrackP) += dt * x.segment<3>(kTrackV);
  // F P Fᵀ by blocks: only the p rows and columns change.
  const Eigen::Matrix<double, 3, kTrackStateDim> v_rows = P.block<3, kTrackStateDim>(kTrackV, 0);
  P.block<3, kTrackStateDim>(kTrackP, 0) += dt * v_rows;
  const Eigen::Matrix<double, kTrackStateDim, 3> v_cols = P.block<kTrackStateDim, 3>(0, kTrackV);
  P.block<kTrackStateDim, 3>(0, kTrackP) += dt * v_cols;
  P += process_noise(dt, params, sigma_accel_xy);
  P = 0.5 * (P + P.transpose()).eval();
}

bool compute_innovation(const TrackVector& x, const TrackCovariance& P, const MeasurementVector& z,
                        const MeasurementCovariance& R, Innovation& out) {
  // H picks p and s: HPHᵀ is the (p, s) sub-block of P.
  MeasurementCovariance s;
  s.block<3, 3>(0, 0) = P.block<3, 3>(kTrackP, kTrackP);
  s.block<3, 3>(0, 3) = P.block<3, 3>(kTrackP, kTrackS);
  s.block<3, 3>(3, 0) = P.block<3, 3>(kTrackS, kTrackP);
  s.block<3, 3>(3, 3) = P.block<3, 3>(kTrackS, kTrackS);
  s += R;
  out.nu.head<3>() = z.head<3>() - x.segment<3>(kTrackP);
  out.nu.tail<3>() = z.tail<3>() - x.segment<3>(kTrackS);
  out.s_llt.compute(s);
  if (out.s_llt.info() != Eigen::Success) return false;
  const MeasurementVector w = out.s_llt.matrixL().solve(out.nu);
  out.d2 = w.squaredNorm();
  // L is lower triangular, so L's leading 2×2 block factors S_xy and w's first two entries
  // are L_xy⁻¹ ν_xy.
  out.d2_xy = w(0) * w(0) + w(1) * w(1);
  double log_det = 0.0;
  for (int i = 0; i < kTrackMeasurementDim; ++i) {
    const double l = out.s_llt.matrixLLT()(i, i);
    if (!(l > 0.0)) return false;
    log_det += 2.0 * std::log(l);
  }
  out.log_det_s = log_det;
  return std::isfinite(out.d2);
}

Vec3 side_cut_lateral_axis(const Detection& d) {
  if (side_cut_of(d.cut) == 0) return Vec3::Zero();
  return Vec3(-std::sin(d.yaw_w), std::cos(d.yaw_w), 0.0);
}

Vec3 side_cut_inner_edge_axis(const Detection& d, const TrackerParams& params) {
  const int side = side_cut_of(d.cut);
  if (!params.side_cut_inner_edge || side == 0) return Vec3::Zero();
  if (d.p_b.x() < params.cut_box_shift_min_depth_m) return Vec3::Zero();
  return static_cast<double>(side) * side_cut_lateral_axis(d);
}

void shift_to_inner_edge(const Vec3& axis, double visible_w, const TrackVector& x,
                         MeasurementVector& z) {
  if (axis.isZero(0.0)) return;  // not a side cut, or side_cut_inner_edge off
  // The visible centre moves at half the obstacle's speed while the border cuts it; the inner
  // edge moves with the obstacle.
  const double shift = 0.5 * (std::fmax(visible_w, x(kTrackS + 1)) - visible_w);
  z.head<3>() += shift * axis;
}

void measure_side_cut_inner_edge(const Detection& d, const TrackerParams& params,
                                 const TrackVector& x, MeasurementVector& z) {
  shift_to_inner_edge(side_cut_inner_edge_axis(d, params), d.size_w(1), x, z);
}

void kalman_update(const Innovation& in, const MeasurementCovariance& R, TrackVector& x,
                   TrackCovariance& P) {
  // PHᵀ: the p and s columns of P.
  Eigen::Matrix<double, kTrackStateDim, kTrackMeasurementDim> pht;
  pht.leftCols<3>() = P.block<kTrackStateDim, 3>(0, kTrackP);
  pht.rightCols<3>() = P.block<kTrackStateDim, 3>(0, kTrackS);
  // K = PHᵀ S⁻¹, solved as S Kᵀ = H P.
  const Eigen::Matrix<double, kTrackMeasurementDim, kTrackStateDim> kt =
      in.s_llt.solve(pht.transpose());
  const Eigen::Matrix<double, kTrackStateDim, kTrackMeasurementDim> k = kt.transpose();
  x += k * in.nu;
  // Joseph form: P = (I − KH) P (I − KH)ᵀ + K R Kᵀ.
  TrackCovariance a = TrackCovariance::Identity();
  a.block<kTrackStateDim, 3>(0, kTrackP) -= k.leftCols<3>();
  a.block<kTrackStateDim, 3>(0, kTrackS) -= k.rightCols<3>();
  const TrackCovariance joseph = a * P * a.transpose() + k * R * k.transpose();
  P = 0.5 * (joseph + joseph.transpose());
}

void kalman_initialise(const MeasurementVector& z, const MeasurementCovariance& R,
                       const TrackerParams& params, TrackVector& x, TrackCovariance& P) {
  x.setZero();
  x.segment<3>(kTrackP) = z.head<3>();
  x.segment<3>(kTrackS) = z.tail<3>();
  P.setZero();
  P.block<3, 3>(kTrackP, kTrackP) = R.block<3, 3>(0, 0);
  P.block<3, 3>(kTrackS, kTrackS) = R.block<3, 3>(3, 3);
  const double vxy = params.initial_sigma_v_xy_mps * params.initial_sigma_v_xy_mps;
  const double vz = params.initial_sigma_v_z_mps * params.initial_sigma_v_z_mps;
  P(kTrackV + 0, kTrackV + 0) = vxy;
  P(kTrackV + 1, kTrackV + 1) = vxy;
  P(kTrackV + 2, kTrackV + 2) = vz;
}

}  // namespace dodge
