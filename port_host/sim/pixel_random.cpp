#include "sim/pixel_random.hpp"

#include <cmath>

namespace dodge::sim {

double inverse_normal_cdf(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00, 2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  // The upper half by symmetry: 1 - p is exact for the dyadic p we use, and Phi(x) - p
  // below keeps its precision.
  if (p > 0.5) return -inverse_normal_cdf(1.0 - p);
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  }
  // One Halley step on Phi(x) - p.
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * 3.141592653589793) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

NormalTable::NormalTable() {
  // Nodes x_j = Phi^-1(j / kCells); in cell j, p = (j + (frac + 0.5) / 2^kFractionBits) / kCells.
  const double cell_frac = 1.0 / (1u << kFractionBits);
  for (std::uint32_t j = 1; j + 1 < kCells; ++j) {
    const double x0 = inverse_normal_cdf(static_cast<double>(j) / kCells);
    const double x1 = inverse_normal_cdf(static_cast<double>(j + 1) / kCells);
    step_[j] = (x1 - x0) * cell_frac;
    base_[j] = x0 + 0.5 * step_[j];
  }
  for (std::uint32_t k = 0; k < (kExactCells << kFractionBits); ++k)
    lower_tail_[k] = inverse_normal_cdf((static_cast<double>(k) + 0.5) * (1.0 / 16777216.0));
}

const NormalTable& NormalTable::instance() {
  static const NormalTable table;
  return table;
}

double NormalTable::tail(std::uint32_t bits24) const {
  // inverse_normal_cdf(p) = -inverse_normal_cdf(1 - p), and 1 - p is value 2^24 - 1 - bits24's p.
  if (bits24 < (kExactCells << kFractionBits)) return lower_tail_[bits24];
  return -lower_tail_[(1u << 24) - 1u - bits24];
}

NormalSequence::NormalSequence() {
  const NormalTable& table = NormalTable::instance();
  // Quantile k at p = (k + 0.5) / 2^20: the 24-bit value k * 16 + 8 of NormalTable.
  for (std::uint32_t k = 0; k < kLength; ++k) {
    const double x = table.normal((k << (24 - kLengthBits)) + (1u << (23 - kLengthBits)));
    q_[k] = static_cast<std::int16_t>(std::lround(x / kScale));
  }
  // Fisher-Yates with a fixed stream: j uniform in [0, k] from the top 32 bits (bias 2^-12 at
  // most, irrelevant for a shuffle).
  std::uint64_t counter = 0x243F6A8885A308D3ull;  // any fixed value
  for (std::uint32_t k = kLength - 1; k > 0; --k) {
    counter += kGoldenGamma;
    const auto j = static_cast<std::uint32_t>(((mix64(counter) >> 32) * (k + 1ull)) >> 32);
    const std::int16_t t = q_[k];
    q_[k] = q_[j];
    q_[j] = t;
  }
}

const NormalSequence& NormalSequence::instance() {
  static const NormalSequence sequence;
  return sequence;
}

}  // namespace dodge::sim
