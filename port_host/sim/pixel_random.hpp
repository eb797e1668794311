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

// The depth noise's Gaussians: one fixed sequence of 2^20 standard normal values, read from a
// per-frame offset, pixel i of a frame taking value (offset + i) mod 2^20 (depth_noise.cpp).
// A frame's pixels (fewer than 2^20: up to 1280 x 800) get distinct values, so within a frame
// they are independent; at a pixel, consecutive frames read values a random distance apart in
// the sequence. The values: the 2^20 quantiles Phi^-1((k + 0.5) / 2^20) (NormalTable::normal,
// exact in the tails), shuffled by a fixed Fisher-Yates permutation, so the sequence has the
// normal distribution's moments to its sampling resolution (|x| <= 4.92) and no order;
// stored as multiples of 2^-12 (int16: a quarter of the doubles' memory, read sequentially;
// at the D435's sigma_z of 0.37 m at 10 m that is 0.09 mm, under the image's 1 mm).
// What this gives up against a fresh draw per pixel and frame: two frames' noise fields are
// the same field shifted by a random number of pixels (in raster order), not independent
// fields; a pixel's noise over time, and neighbouring pixels' within a frame, are independent.
class NormalSequence {
 public:
  static constexpr int kLengthBits = 20;
  static constexpr std::uint32_t kLength = 1u << kLengthBits;
  static constexpr std::uint32_t kMask = kLength - 1u;
  static constexpr double kScale = 0x1p-12;  // value(i) = values()[i] * kScale

  static const NormalSequence& instance();  // built on first use, no heap

  const std::int16_t* values() const { return q_; }
  double value(std::uint32_t i) const { return q_[i & kMask] * kScale; }

 private:
  NormalSequence();
  std::int16_t q_[kLength]{};
};

}  // namespace dodge::sim
