#pragma once
// Random numbers for the sim world. std::mt19937_64's output is fixed by the standard but the
// std:: distributions are not (their algorithms differ between standard libraries), so the
// transforms are our own: one seed gives the same run on every build.
#include <cmath>
#include <cstdint>
#include <random>

namespace dodge::world {

// Uniform in [0, 1) with 53 random bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

// Standard normal by Box-Muller, one value per call (no cached second value, so the stream
// position depends only on the number of calls).
inline double standard_normal(std::mt19937_64& rng) {
  const double u1 = 1.0 - uniform01(rng);  // (0, 1]: log is finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// Seeds derived from one run seed for each independent random stream (plant gusts, estimator,
// renderer), so adding draws to one stream never shifts another. SplitMix64 finaliser.
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace dodge::world
