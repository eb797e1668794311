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
#include <cmath>
#include <cstdint>

#include "sim/pixel_random.hpp"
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

namespace noise_detail {

// Random numbers of one frame, all from its key: the Gaussians (NormalSequence from the key's
// top 20 bits on: pixel i takes value offset + i), the edge dropouts (a counter-based stream,
// drawn only in the band) and the random dropouts (another, one value per dropout: the gaps
// between dropped pixels).
inline constexpr std::uint64_t kEdgeStream = 0x5851F42D4C957F2Dull;
inline constexpr std::uint64_t kGapStream = 0x14057B7EF767814Full;

// Random dropouts, i.i.d. Bernoulli(p) per pixel index, as the gaps between them: the number
// of kept pixels before the next dropped one is geometric, floor(ln U / ln(1 - p)).
class DropoutGaps {
 public:
  DropoutGaps(double p, std::uint64_t key, std::int64_t pixels)
      : log_keep_(std::log1p(-p)), never_(p <= 0.0), counter_(key ^ kGapStream), limit_(pixels) {
    next_ = never_ ? limit_ : gap();
  }
  // The next dropped pixel index (pixels are visited in increasing order); advance() moves on
  // to the one after.
  std::int64_t next() const { return next_; }
  void advance() { next_ += 1 + gap(); }

 private:
  std::int64_t gap() {
    counter_ += kGoldenGamma;
    const double u = (static_cast<double>(mix64(counter_) >> 11) + 1.0) * 0x1p-53;  // (0, 1]
    const double g = std::floor(std::log(u) / log_keep_);  // p = 1: -0
    return g < static_cast<double>(limit_) ? static_cast<std::int64_t>(g) : limit_;
  }
  double log_keep_;
  bool never_;
  std::uint64_t counter_;
  std::int64_t limit_;
  std::int64_t next_ = 0;
};

struct RowNoise {
  const std::int16_t* sequence = nullptr;  // NormalSequence::values()
  std::uint32_t offset = 0;                // the frame's start in it
  std::uint32_t edge_threshold = 0;
  double sigma_per_z2 = 0.0, z_min = 0.0, z_max = 0.0;
  // The same as float, for the float kernels (the range's ends rounded to float).
  float sigma_per_z2_f = 0.0f, z_min_f = 0.0f, z_max_f = 0.0f;
  std::uint64_t key = 0;
  // Every depth in [z_min, z_max] stays in (0.5 mm, 65.535 m] with any noise value: to_mm()'s
  // tests are not needed.
  bool in_encodable_range = false;
};

// Row scratch of the row kernels.
struct RowScratch {
  std::int32_t* hit;    // w: 1 for a hit
  std::int32_t* mm;     // w
};

}  // namespace noise_detail

// measure_depth() in steps, for a renderer that completes the exact depth in bands of rows
// (depth_renderer.cpp: each band is measured while it is in cache): rows_ready(r) says rows
// [0, r) are final, and measures every row whose band and noise they settle. The same image as
// measure_depth() (which is rows_ready(h) at once), whatever the steps.
class FrameMeasurer {
 public:
  FrameMeasurer(const float* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                std::uint64_t key, std::uint8_t* band, float* row_scratch,
                std::int32_t* int_scratch, std::uint16_t* depth_mm,
                SimdKernel kernel = SimdKernel::Auto);
  void rows_ready(int rows);  // non-decreasing; h completes the image
  int dropped() const { return dropped_; }
  int hits() const { return hits_; }

 private:
  const float* exact_m_;
  int w_, h_;
  DepthNoise noise_;
  std::uint8_t* band_;
  float* edge_flags_;
  noise_detail::RowScratch scratch_;
  std::uint16_t* depth_mm_;
  bool avx2_;
  noise_detail::DropoutGaps gaps_;
  noise_detail::RowNoise rn_;
  int steps_total_ = 0, steps_done_ = 0;
  int dropped_ = 0, hits_ = 0;
};

// The measured image (w x h): depth_mm[i] from exact_m[i] (float metres, the renderer's depth
// buffer; +inf = no hit: 0), with the noise
// model applied using `key`'s random numbers (the streams of depth_noise.cpp) when
// noise.enabled, else rounded to mm. The noise: a valid hit reads 0 when out of range, in the
// band of edge_band_px pixels on the far side of a horizontal or vertical depth edge (with
// edge_dropout_prob), or at random (dropout_prob); otherwise z + sigma_z * N(0, 1).
// Scratch: band w x h bytes, row_scratch w floats, int_scratch 2 w ints (more is fine).
// The noisy depth z + sigma_z x and its millimetres are computed in float (noise-free: to_mm()
// of the float depth as double), so within 1 mm of the double computation.
// Returns the number of valid hits the noise set to 0, and the number of hits in `hits`.
// `kernel`: simd_kernel.hpp (the same source built for AVX2: eight edge flags a test, four
// pixels a vector).
int measure_depth(const float* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                  std::uint64_t key, std::uint8_t* band, float* row_scratch,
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
