#pragma once
// D435-like depth noise. Stereo depth error grows with the square of depth:
//   sigma_z = z^2 * subpixel / (f * B)
// (f the focal length in pixels, B the baseline, subpixel the disparity error in pixels; the
// D435 has B = 0.05 m and about 0.08 px), plus random dropouts and missing data in the band
// next to depth discontinuities, where only one imager sees the background.
//
// The random numbers: one key per frame drawn from the caller's std::mt19937_64 (whose output
// the standard fixes); the Gaussians read pixel_random.hpp's NormalSequence (a fixed sequence
// of 2^20 standard normal values) from an offset taken from the key, pixel i of the frame
// value offset + i; pixel_random.hpp's counter-based generator gives 16 bits for the edge
// dropout of a pixel in the band, and the random dropouts as geometric gaps between them (one
// value per dropped pixel, not one per pixel). Integer arithmetic and tables: one seed
// renders the same image on every build, and cheaply (the simulator renders 60 frames of
// 848 x 480 per simulated second: a sequential read per pixel, where hashing and a tabulated
// inverse CDF per pixel cost 40 % of a simulation).
#include <cstdint>

#include "sim/simd_kernel.hpp"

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

bool valid(const DepthNoise& noise);

// The measured image (w x h): depth_mm[i] from exact_m[i] (+inf = no hit: 0), with the noise
// model applied using `key`'s random numbers (the streams of depth_noise.cpp) when
// noise.enabled, else rounded to mm. The noise: a valid hit reads 0 when out of range, in the
// band of edge_band_px pixels on the far side of a horizontal or vertical depth edge (with
// edge_dropout_prob), or at random (dropout_prob); otherwise z + sigma_z * N(0, 1).
// Scratch: band w x h bytes, row_scratch w doubles, int_scratch 2 w ints (more is fine).
// Returns the number of valid hits the noise set to 0, and the number of hits in `hits`.
// `kernel`: simd_kernel.hpp (the same source built for AVX2: eight edge flags a test, four
// pixels a vector).
int measure_depth(const double* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                  std::uint64_t key, std::uint8_t* band, double* row_scratch,
                  std::int32_t* int_scratch, std::uint16_t* depth_mm, int& hits,
                  SimdKernel kernel = SimdKernel::Auto);

// Metres to millimetres, rounded half away from zero; 0 for no data (non-positive, NaN, or
// beyond 65.535 m), at least 1 for a valid depth. x + 0.5 truncated equals std::lround(x)
// for x >= 0.5 (no carry past an integer: the sum is exact or rounds within its binade), and
// below that both end at the floor of 1.
inline std::uint16_t to_mm(double z_m) {
  if (!(z_m > 0.0) || z_m > 65.535) return 0;
  const long mm = static_cast<long>(z_m * 1000.0 + 0.5);
  return static_cast<std::uint16_t>(mm < 1 ? 1 : (mm > 65535 ? 65535 : mm));
}

}  // namespace dodge::sim
