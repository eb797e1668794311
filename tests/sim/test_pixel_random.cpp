// The noise's random numbers: the tabulated Gaussian against the exact inverse CDF and its
// moments, the normal sequence built from it (moments, no order), the per-pixel generator's
// independence of the pixel index, and to_mm's rounding.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "sim/depth_noise.hpp"
#include "sim/pixel_random.hpp"

using namespace dodge::sim;

TEST_CASE("inverse normal CDF: known quantiles") {
  CHECK(std::abs(inverse_normal_cdf(0.5)) < 1e-15);
  CHECK(std::abs(inverse_normal_cdf(0.975) - 1.959963984540054) < 1e-13);
  CHECK(std::abs(inverse_normal_cdf(0.8413447460685429) - 1.0) < 1e-13);
  CHECK(std::abs(inverse_normal_cdf(1e-6) + 4.753424308822899) < 1e-12);
  CHECK(std::abs(inverse_normal_cdf(0.02) + 2.053748910631823) < 1e-13);
}

TEST_CASE("tabulated normal: within 5e-4 of the exact quantile, 3e-6 for |x| < 1.86") {
  const NormalTable& table = NormalTable::instance();
  double worst = 0.0, worst_inner = 0.0;
  for (std::uint32_t bits = 0; bits < (1u << 24); bits += 97) {
    const double exact = inverse_normal_cdf((bits + 0.5) / 16777216.0);
    const double e = std::abs(table.normal(bits) - exact);
    worst = std::max(worst, e);
    if (std::abs(exact) < 1.86) worst_inner = std::max(worst_inner, e);
  }
  INFO("worst " << worst << " within 1.86: " << worst_inner);
  CHECK(worst < 5e-4);
  CHECK(worst_inner < 3e-6);
  CHECK(table.normal(0) == inverse_normal_cdf(0.5 / 16777216.0));  // the tails: exact
  CHECK(table.normal((1u << 24) - 1) == -table.normal(0));
  CHECK(std::abs(table.normal(0) + 5.419983174916869) < 1e-12);    // the extreme, p = 2^-25
}

TEST_CASE("tabulated normal: moments and coverage of uniform bits", "[property]") {
  const NormalTable& table = NormalTable::instance();
  double sum = 0.0, sum2 = 0.0, sum4 = 0.0;
  long in1 = 0, in2 = 0, in3 = 0;
  const long n = 2'000'000;
  std::uint64_t counter = 12345;
  for (long i = 0; i < n; ++i) {
    counter += kGoldenGamma;
    const double x = table.normal(static_cast<std::uint32_t>(mix64(counter) >> 40));
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
    in1 += std::abs(x) < 1.0;
    in2 += std::abs(x) < 2.0;
    in3 += std::abs(x) < 3.0;
  }
  CHECK(std::abs(sum / n) < 0.003);
  CHECK(std::abs(sum2 / n - 1.0) < 0.004);
  CHECK(std::abs(sum4 / n - 3.0) < 0.03);  // a Gaussian's kurtosis, not a uniform sum's
  CHECK(std::abs(in1 / double(n) - 0.682689) < 0.001);
  CHECK(std::abs(in2 / double(n) - 0.954500) < 0.0005);
  CHECK(std::abs(in3 / double(n) - 0.997300) < 0.0002);
}

TEST_CASE("normal sequence: the normal distribution's moments, coverage and tails", "[property]") {
  const NormalSequence& seq = NormalSequence::instance();
  double sum = 0.0, sum2 = 0.0, sum3 = 0.0, sum4 = 0.0, worst = 0.0;
  long in1 = 0, in2 = 0, in3 = 0;
  const long n = NormalSequence::kLength;
  for (long i = 0; i < n; ++i) {
    const double x = seq.value(static_cast<std::uint32_t>(i));
    sum += x;
    sum2 += x * x;
    sum3 += x * x * x;
    sum4 += x * x * x * x;
    worst = std::max(worst, std::abs(x));
    in1 += std::abs(x) < 1.0;
    in2 += std::abs(x) < 2.0;
    in3 += std::abs(x) < 3.0;
  }
  INFO("mean " << sum / n << " var " << sum2 / n << " kurtosis " << sum4 / n << " max " << worst);
  // The quantiles of 2^20 strata: the moments to their resolution (a random sample of this
  // size would be off by about 1e-3 in the mean and 1.4e-3 in the variance).
  CHECK(std::abs(sum / n) < 1e-5);
  CHECK(std::abs(sum2 / n - 1.0) < 1e-4);
  CHECK(std::abs(sum3 / n) < 1e-4);
  CHECK(std::abs(sum4 / n - 3.0) < 2e-3);
  // Coverage: values are multiples of 2^-12, which moves a boundary's count by up to
  // 2 phi(x) 2^-13 of the values.
  CHECK(std::abs(in1 / double(n) - 0.682689) < 1e-4);
  CHECK(std::abs(in2 / double(n) - 0.954500) < 1e-4);
  CHECK(std::abs(in3 / double(n) - 0.997300) < 1e-4);
  CHECK(worst < 4.92);  // under depth_noise.cpp's kMaxNormal
  CHECK(worst > 4.9);   // Phi^-1(0.5 / 2^20) = -4.9136
}

TEST_CASE("normal sequence: no order, so neighbouring pixels' noise is uncorrelated") {
  const NormalSequence& seq = NormalSequence::instance();
  const long n = NormalSequence::kLength;
  // Lags of horizontal neighbours, a few pixels apart, and the rows of 848 and 640 pixels
  // (vertical neighbours); 5 / sqrt(n) is five standard errors of a sample correlation.
  for (long lag : {1L, 2L, 3L, 8L, 640L, 848L, 1696L, 4096L}) {
    double c = 0.0;
    for (long i = 0; i < n; ++i)
      c += seq.value(static_cast<std::uint32_t>(i)) * seq.value(static_cast<std::uint32_t>(i + lag));
    INFO("lag " << lag << " correlation " << c / n);
    CHECK(std::abs(c / n) < 5.0 / std::sqrt(static_cast<double>(n)));
  }
  // Long runs of one sign would show a sorted remnant: the runs of a random sequence have mean
  // length 2.
  long runs = 1;
  for (long i = 1; i < n; ++i)
    runs += (seq.value(static_cast<std::uint32_t>(i)) < 0.0) != (seq.value(static_cast<std::uint32_t>(i - 1)) < 0.0);
  CHECK(std::abs(static_cast<double>(n) / runs - 2.0) < 0.01);
}

TEST_CASE("pixel_random: a counter-based stream, the same as the stepped counter") {
  std::uint64_t counter = 99;
  for (std::uint64_t i = 0; i < 1000; ++i) {
    counter += kGoldenGamma;
    REQUIRE(pixel_random(99, i) == mix64(counter));
  }
  CHECK(pixel_random(99, 0) != pixel_random(100, 0));
}

TEST_CASE("to_mm: rounds half away from zero as std::lround, at least 1, 0 for no data") {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> mm(0, 65535);
  for (int i = 0; i < 200000; ++i) {
    const int m = mm(rng);
    // Values at and next to the half-millimetre boundaries, where truncating x + 0.5 could differ.
    const double half = (m + 0.5) / 1000.0;
    for (double z : {half, std::nextafter(half, 0.0), std::nextafter(half, 1e9), m / 1000.0}) {
      if (!(z > 0.0) || z > 65.535) {
        CHECK(to_mm(z) == 0);
        continue;
      }
      const long expected = std::clamp(std::lround(z * 1000.0), 1L, 65535L);
      REQUIRE(to_mm(z) == expected);
    }
  }
  CHECK(to_mm(0.0) == 0);
  CHECK(to_mm(-1.0) == 0);
  CHECK(to_mm(std::nan("")) == 0);
  CHECK(to_mm(HUGE_VAL) == 0);
  CHECK(to_mm(1e-7) == 1);
  CHECK(to_mm(65.535) == 65535);
  CHECK(to_mm(65.536) == 0);
}
