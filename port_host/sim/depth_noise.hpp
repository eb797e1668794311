#pragma once
// D435-like depth noise. Stereo depth error grows with the square of depth:
//   sigma_z = z^2 * subpixel / (f * B)
// (f the focal length in pixels, B the baseline, subpixel the disparity error in pixels; the
// D435 has B = 0.05 m and about 0.08 px), plus random dropouts and missing data in the band
// next to depth discontinuities, where only one imager sees the background.
//
// The random numbers are drawn from std::mt19937_64 (whose output the standard fixes) through
// our own uniform and Box-Muller transforms, not the std:: distributions (whose algorithms
// differ between standard libraries), so one seed renders the same image on every build.
#include <cstdint>
#include <random>

namespace dodge::sim {

struct DepthNoise {
  bool enabled = false;            // false: exact depth, rounded to mm
  double baseline_m = 0.05;        // B, the D435's stereo baseline
  double subpixel = 0.08;          // disparity error, pixels
  double dropout_prob = 0.01;      // any valid pixel reads 0 with this probability
  double edge_dropout_prob = 0.5;  // a pixel in the band beside a depth edge reads 0
  int edge_band_px = 2;            // width of that band, on the far (background) side
  double edge_jump_ratio = 0.05;   // a depth edge: neighbours differ by more than this x depth
  double min_range_m = 0.2;        // nearer returns read 0 (the D435's minimum depth)
  double max_range_m = 10.0;       // farther returns read 0

  // sigma_z at depth z for focal length f_px.
  double sigma_m(double z_m, double f_px) const { return z_m * z_m * subpixel / (f_px * baseline_m); }
};

// Uniform in [0, 1) with 53 random bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}
// Standard normal (Box-Muller, one value per call).
double standard_normal(std::mt19937_64& rng);

}  // namespace dodge::sim
