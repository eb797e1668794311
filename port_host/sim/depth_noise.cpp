#include "sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "sim/pixel_random.hpp"

// An AVX2 copy of the row kernels, chosen at run time, on x86-64 (GCC and Clang): the same
// source and the same image as the portable copy, faster.
#if defined(__x86_64__) && defined(__GNUC__)
#define DODGE_SIM_HAVE_AVX2 1
#include <immintrin.h>
#else
#define DODGE_SIM_HAVE_AVX2 0
#endif

namespace dodge::sim {
namespace {

constexpr double kNoHitDepth = std::numeric_limits<double>::infinity();
constexpr double kMaxNormal = 5.0;  // |NormalSequence::value()| <= 4.92 (tests/sim)

// A depth edge between neighbours a and b (+inf = no hit): |a - b| > ratio * min(a, b). With
// one of them infinite the difference is infinite (an edge); with both, NaN (none).
// As 1.0 / 0.0: this form vectorises (SSE2, NEON).
inline float edge_flag(float a, float b, float ratio) {
  const float lo = a < b ? a : b;
  return std::abs(a - b) > ratio * lo ? 1.0f : 0.0f;
}

// Probability p as a threshold on `bits` uniform bits: P(r < threshold) = p.
std::uint32_t threshold(double p, int bits) {
  return static_cast<std::uint32_t>(std::lround(p * static_cast<double>(1u << bits)));
}

}  // namespace

bool valid(const DepthNoise& n) {
  auto prob = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
  return std::isfinite(n.baseline_m) && n.baseline_m > 0.0 && std::isfinite(n.subpixel) &&
         n.subpixel >= 0.0 && prob(n.dropout_prob) && prob(n.edge_dropout_prob) &&
         n.edge_band_px >= 0 && std::isfinite(n.edge_jump_ratio) && n.edge_jump_ratio > 0.0 &&
         std::isfinite(n.min_range_m) && std::isfinite(n.max_range_m) &&
         n.min_range_m >= 0.0 && n.max_range_m > n.min_range_m;
}

namespace {

constexpr std::uint64_t kEdgeStream = noise_detail::kEdgeStream;
using noise_detail::DropoutGaps;
using noise_detail::RowNoise;
using noise_detail::RowScratch;

}  // namespace

// The row kernels, once per instruction set (depth_noise_rows.inc).
namespace portable {
namespace {
#define DODGE_NOISE_TARGET
#define DODGE_NOISE_AVX2 0
#include "sim/depth_noise_rows.inc"
#undef DODGE_NOISE_TARGET
#undef DODGE_NOISE_AVX2
}  // namespace
}  // namespace portable

#if DODGE_SIM_HAVE_AVX2
namespace avx2 {
namespace {
#define DODGE_NOISE_TARGET __attribute__((target("avx2")))
#define DODGE_NOISE_AVX2 1
#include "sim/depth_noise_rows.inc"
#undef DODGE_NOISE_TARGET
#undef DODGE_NOISE_AVX2
}  // namespace
}  // namespace avx2
#endif

namespace {

}  // namespace

FrameMeasurer::FrameMeasurer(const float* exact_m, int w, int h, const DepthNoise& noise,
                             double f_px, std::uint64_t key, std::uint8_t* band,
                             float* row_scratch, std::int32_t* int_scratch,
                             std::uint16_t* depth_mm, SimdKernel kernel)
    : exact_m_(exact_m), w_(w), h_(h), noise_(noise), band_(band), edge_flags_(row_scratch),
      scratch_{int_scratch, int_scratch + w}, depth_mm_(depth_mm), avx2_(use_avx2(kernel)),
      gaps_(noise.dropout_prob, key, static_cast<std::int64_t>(w) * h) {
  rn_.sequence = NormalSequence::instance().values();
  rn_.offset = static_cast<std::uint32_t>(key >> (64 - NormalSequence::kLengthBits));
  rn_.edge_threshold = threshold(noise.edge_dropout_prob, 16);
  rn_.sigma_per_z2 = noise.sigma_m(1.0, f_px);
  rn_.z_min = noise.min_range_m;
  rn_.z_max = noise.max_range_m;
  rn_.sigma_per_z2_f = static_cast<float>(rn_.sigma_per_z2);
  rn_.z_min_f = static_cast<float>(rn_.z_min);
  rn_.z_max_f = static_cast<float>(rn_.z_max);
  rn_.key = key;
  // z - s z^2 x and z + s z^2 x over [z_min, z_max] and |x| <= kMaxNormal: the lower one is
  // concave (least at an end), the upper one increasing.
  auto low = [&](double z) { return z - rn_.sigma_per_z2 * z * z * kMaxNormal; };
  rn_.in_encodable_range = low(rn_.z_min) > 0.0005 && low(rn_.z_max) > 0.0005 &&
                           rn_.z_max + rn_.sigma_per_z2 * rn_.z_max * rn_.z_max * kMaxNormal < 65.535;
  const int lag = noise.edge_band_px > 0 ? noise.edge_band_px - 1 : 0;
  steps_total_ = noise.enabled ? h + lag : h;
}

void FrameMeasurer::rows_ready(int rows) {
  rows = std::min(rows, h_);
  if (!noise_.enabled) {
    // Row by row, nothing carried over: the rows themselves.
    if (rows <= steps_done_) return;
    const std::size_t i0 = static_cast<std::size_t>(steps_done_) * w_;
    const int pixels = (rows - steps_done_) * w_;
#if DODGE_SIM_HAVE_AVX2
    if (avx2_)
      hits_ += avx2::exact_frame(exact_m_ + i0, pixels, depth_mm_ + i0);
    else
#endif
      hits_ += portable::exact_frame(exact_m_ + i0, pixels, depth_mm_ + i0);
    steps_done_ = rows;
    return;
  }
  // Step s reads rows s and s + 1: with rows [0, rows) final, steps below rows - 1 (all of them
  // once the frame is complete).
  const int s_end = rows == h_ ? steps_total_ : std::max(steps_done_, rows - 1);
  if (s_end <= steps_done_) return;
#if DODGE_SIM_HAVE_AVX2
  if (avx2_)
    dropped_ += avx2::noisy_steps(exact_m_, w_, h_, noise_, rn_, gaps_, band_, edge_flags_, scratch_,
                                  depth_mm_, hits_, steps_done_, s_end);
  else
#endif
    dropped_ += portable::noisy_steps(exact_m_, w_, h_, noise_, rn_, gaps_, band_, edge_flags_,
                                      scratch_, depth_mm_, hits_, steps_done_, s_end);
  steps_done_ = s_end;
}

int measure_depth(const float* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                  std::uint64_t key, std::uint8_t* band, float* row_scratch,
                  std::int32_t* int_scratch, std::uint16_t* depth_mm, int& hits,
                  SimdKernel kernel) {
  FrameMeasurer measurer(exact_m, w, h, noise, f_px, key, band, row_scratch, int_scratch,
                         depth_mm, kernel);
  measurer.rows_ready(h);
  hits = measurer.hits();
  return measurer.dropped();
}

}  // namespace dodge::sim
