#pragma once
// Fast deterministic random numbers for the depth noise, one 64-bit value per pixel.
//
// Counter-based: pixel i of a frame gets splitmix64's output function applied to
// key + (i + 1) * golden (Steele et al. 2014, the generator Java's SplittableRandom uses), so a
// pixel's numbers depend only on the frame's key and its index (not on which other pixels
// hit something), the loop needs no state carried from pixel to pixel, and each value costs
// a few integer operations. Integer arithmetic only: the same on every build.
#include <cstdint>

namespace dodge::sim {

inline constexpr std::uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// splitmix64's output function.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The value of pixel i of the frame with `key` (a loop over pixels steps the counter instead).
inline std::uint64_t pixel_random(std::uint64_t key, std::uint64_t i) {
  return mix64(key + (i + 1) * kGoldenGamma);
}

// The inverse standard normal CDF, to about 1e-15 (Acklam's rational approximation and one
// Halley step on std::erfc); for p in (0, 1). Builds NormalTable, serves its tails.
double inverse_normal_cdf(double p);

// A standard normal value from 24 uniform bits: the inverse normal CDF at
// p = (bits + 0.5) / 2^24, interpolated linearly in 4096 cells (exact at the cell edges), and
// exact in the kExactCells outermost cells at each end (|x| > 2.88, 1 pixel in 256), where the
// curve bends too much for a chord: tabulated per value there (inverse_normal_cdf() at build
// time; the upper tail by symmetry), as computing them took 4 % of a simulation. Error (tests/sim/test_pixel_random.cpp): below
// 5e-4 anywhere, 3e-6 for |x| < 1.86. |x| <= 5.42.
class NormalTable {
 public:
  static const NormalTable& instance();  // built on first use, no heap

  // The chords, for vectorised lookups (depth_noise_rows.inc): for bits24 whose cell
  // (bits24 >> kFractionBits) is not in the kExactCells at either end,
  // normal(bits24) = bases()[cell] + steps()[cell] * (bits24 & kFractionMask).
  static constexpr int kFractionBits = 12;
  static constexpr std::uint32_t kFractionMask = (1u << kFractionBits) - 1u;
  static constexpr std::uint32_t kExactCells = 8;
  const double* bases() const { return base_; }
  const double* steps() const { return step_; }

  double normal(std::uint32_t bits24) const {
    const std::uint32_t cell = bits24 >> kFractionBits;
    // Unsigned wrap: cells below kExactCells fail the test as well as those above.
    if (cell - kExactCells >= kCells - 2u * kExactCells) return tail(bits24);
    const auto frac = static_cast<double>(bits24 & kFractionMask);
    return base_[cell] + step_[cell] * frac;
  }

 private:
  static constexpr int kCellBits = 24 - kFractionBits;
  static constexpr std::uint32_t kCells = 1u << kCellBits;
  NormalTable();
  double tail(std::uint32_t bits24) const;
  // Within cell j: x = base_[j] + step_[j] * frac, frac the low bits (the cell's midpoints).
  double base_[kCells]{};
  double step_[kCells]{};
  // The lower tail's values: lower_tail_[k] for bits24 = k < kExactCells cells.
  double lower_tail_[kExactCells << kFractionBits]{};
};

}  // namespace dodge::sim
