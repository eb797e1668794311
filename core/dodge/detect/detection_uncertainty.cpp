#include "dodge/detect/detection_uncertainty.hpp"

#include <cmath>

namespace dodge {

double stereo_depth_sigma_m(double depth_m, double f_px, const DetectorParams& params) {
  return depth_m * depth_m * params.stereo_subpixel / (f_px * params.stereo_baseline_m);
}

Mat3 position_covariance_b(const Vec3& p_b, const CameraIntrinsics& k, const DetectorParams& p) {
  const double x = p_b.x();
  const double sigma_d =
      std::hypot(p.depth_sigma_floor_m, p.depth_sigma_gain * stereo_depth_sigma_m(x, k.fx, p));
  const double sigma_y = std::hypot(p.lateral_sigma_floor_m, p.pixel_sigma_px * x / k.fx);
  const double sigma_z = std::hypot(p.lateral_sigma_floor_m, p.pixel_sigma_px * x / k.fy);
  const Vec3 ray = p_b / x;
  Mat3 sigma = (sigma_d * sigma_d) * (ray * ray.transpose());
  sigma(1, 1) += sigma_y * sigma_y;
  sigma(2, 2) += sigma_z * sigma_z;
  return sigma;
}

Mat3 cut_box_covariance_b(bool cut_vertical, const DetectorParams& p) {
  const double s = cut_vertical ? p.cut_position_sigma_m : 0.0;
  return Vec3(0.0, 0.0, s * s).asDiagonal();
}

Mat3 size_covariance_b(const Vec3& p_b, const CameraIntrinsics& k, const DetectorParams& p) {
  const double x = p_b.x();
  const double sigma_l =
      std::hypot(p.size_sigma_floor_m, p.size_sigma_gain * stereo_depth_sigma_m(x, k.fx, p));
  const double sigma_w = std::hypot(p.size_sigma_floor_m, p.size_pixel_sigma_px * x / k.fx);
  const double sigma_h = std::hypot(p.size_sigma_floor_m, p.size_pixel_sigma_px * x / k.fy);
  return Vec3(sigma_l * sigma_l, sigma_w * sigma_w, sigma_h * sigma_h).asDiagonal();
}

}  // namespace dodge
