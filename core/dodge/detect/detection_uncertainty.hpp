#pragma once
// The detection uncertainty model: the paper's "empirically determined" Sigma_o^B and
// Sigma_o,s^B (§III-A-2), in the form of the stereo error. A D435's depth error grows with the
// square of depth, sigma_z(d) = d^2 * subpixel / (f * B); the detected centre's depth error is
// gain * sigma_z with a floor (the shape error of the box model, which noise-free images show),
// along the line of sight; across it the box centre is known to pixel_sigma_px pixels. The
// defaults cover the errors the tests measure on rendered people (tests/detect, "uncertainty
// covers the measured error").
#include "dodge/detect/detector_params.hpp"
#include "dodge/types.hpp"

namespace dodge {

// sigma_z(d) = d^2 * subpixel / (f * B).
double stereo_depth_sigma_m(double depth_m, double f_px, const DetectorParams& params);

// Sigma_o^B: sigma_d^2 r r^T + diag(0, sigma_y^2, sigma_z^2), r = p_b / x_b the line of sight
// (depth error moves the point along its ray), sigma_d = hypot(floor, gain sigma_z(x)),
// sigma_y = hypot(lateral floor, pixel_sigma x / fx), sigma_z likewise with fy.
Mat3 position_covariance_b(const Vec3& p_b, const CameraIntrinsics& intrinsics,
                           const DetectorParams& params);

// Added to Sigma_o^B for a box cut by the top or bottom image border: diag(0, 0, s^2),
// s = cut_position_sigma_m (zero when not cut). Boxes cut at the left or right keep their
// lateral sigma: the tracker needs their lateral motion as a person walks into view
// (docs/tuning.md "2026-12-14: cut position sigma 0.5 m").
Mat3 cut_box_covariance_b(bool cut_vertical, const DetectorParams& params);

// Sigma_o,s^B = diag(sigma_l^2, sigma_w^2, sigma_h^2): the thickness comes from depths
// (hypot(floor, size_gain sigma_z(x))), width and height from pixel extents
// (hypot(floor, size_pixel_sigma x / f)).
Mat3 size_covariance_b(const Vec3& p_b, const CameraIntrinsics& intrinsics,
                       const DetectorParams& params);

}  // namespace dodge
