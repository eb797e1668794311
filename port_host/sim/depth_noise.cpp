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
inline double edge_flag(double a, double b, double ratio) {
  const double lo = a < b ? a : b;
  return std::abs(a - b) > ratio * lo ? 1.0 : 0.0;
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

// Random numbers of one frame, all from its key: the Gaussians (NormalSequence from the key's
// top 20 bits on: pixel i takes value offset + i), the edge dropouts (a counter-based stream,
// drawn only in the band) and the random dropouts (another, one value per dropout: the gaps
// between dropped pixels).
constexpr std::uint64_t kEdgeStream = 0x5851F42D4C957F2Dull;
constexpr std::uint64_t kGapStream = 0x14057B7EF767814Full;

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
  std::uint64_t key = 0;
  // Every depth in [z_min, z_max] stays in (0.5 mm, 65.535 m] with any noise value: to_mm()'s
  // tests are not needed.
  bool in_encodable_range = false;
};

// Row scratch of measure_row().
struct RowScratch {
  std::int32_t* hit;    // w: 1 for a hit
  std::int32_t* mm;     // w
};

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

int measure_depth(const double* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                  std::uint64_t key, std::uint8_t* band, double* row_scratch,
                  std::int32_t* int_scratch, std::uint16_t* depth_mm, int& hits,
                  SimdKernel kernel) {
  [[maybe_unused]] const bool avx2_code = use_avx2(kernel);
  hits = 0;
  if (!noise.enabled) {
#if DODGE_SIM_HAVE_AVX2
    if (avx2_code) {
      hits = avx2::exact_frame(exact_m, w * h, depth_mm);
      return 0;
    }
#endif
    hits = portable::exact_frame(exact_m, w * h, depth_mm);
    return 0;
  }
  double* edge_flags = row_scratch;
  const RowScratch scratch{int_scratch, int_scratch + w};
  RowNoise rn;
  rn.sequence = NormalSequence::instance().values();
  rn.offset = static_cast<std::uint32_t>(key >> (64 - NormalSequence::kLengthBits));
  rn.edge_threshold = threshold(noise.edge_dropout_prob, 16);
  rn.sigma_per_z2 = noise.sigma_m(1.0, f_px);
  rn.z_min = noise.min_range_m;
  rn.z_max = noise.max_range_m;
  rn.key = key;
  // z - s z^2 x and z + s z^2 x over [z_min, z_max] and |x| <= kMaxNormal: the lower one is
  // concave (least at an end), the upper one increasing.
  auto low = [&](double z) { return z - rn.sigma_per_z2 * z * z * kMaxNormal; };
  rn.in_encodable_range = low(rn.z_min) > 0.0005 && low(rn.z_max) > 0.0005 &&
                          rn.z_max + rn.sigma_per_z2 * rn.z_max * rn.z_max * kMaxNormal < 65.535;
  DropoutGaps gaps(noise.dropout_prob, key, static_cast<std::int64_t>(w) * h);
#if DODGE_SIM_HAVE_AVX2
  if (avx2_code)
    return avx2::noisy_frame(exact_m, w, h, noise, rn, gaps, band, edge_flags, scratch, depth_mm, hits);
#endif
  return portable::noisy_frame(exact_m, w, h, noise, rn, gaps, band, edge_flags, scratch, depth_mm, hits);
}

}  // namespace dodge::sim
