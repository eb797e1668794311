// The D435-like noise model: sigma_z = z^2 * subpixel / (f * B), dropouts, edge bands, and a
// seeded generator that reproduces an image exactly.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "sim/depth_renderer.hpp"
#include "sim/pixel_random.hpp"
#include "sim/ray_intersect.hpp"

using namespace dodge;
using namespace dodge::sim;

namespace {

const CameraIntrinsics kK{430.0, 430.0, 424.0, 240.0};

PoseEstimate level_camera() {
  PoseEstimate pose;
  pose.p_w = Vec3(0, 0, 1.2);
  return pose;
}

}  // namespace

TEST_CASE("noise: a wall's depth scatter follows sigma_z = z^2 * 0.08 / (f * B)", "[property]") {
  auto z = GENERATE(1.0, 3.0, 5.0);
  auto seed = GENERATE(11u, 12u);
  Scene scene;
  scene.add_plane(Vec3(z, 0, 0), Vec3::UnitX());
  DepthImage image(848, 480);
  std::mt19937_64 rng(seed);
  DepthNoise noise;
  noise.enabled = true;
  noise.dropout_prob = 0.05;
  REQUIRE(render(scene, kK, level_camera(), noise, rng, image) == Status::Ok);
  double sum = 0.0, sum2 = 0.0;
  int n = 0, zeros = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      const int mm = image.depth_mm(u, v);
      if (mm == 0) {
        ++zeros;
        continue;
      }
      const double e = mm / 1000.0 - z;
      sum += e;
      sum2 += e * e;
      ++n;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double expected = noise.sigma_m(z, kK.fx);
  INFO("z " << z << " mean " << mean << " sd " << sd << " expected " << expected);
  CHECK(std::abs(mean) < 0.001 + 0.05 * expected);
  // mm rounding adds 1/12 mm^2 of variance
  CHECK(std::abs(sd - std::sqrt(expected * expected + 1e-6 / 12.0)) < 0.03 * expected + 1e-4);
  CHECK(std::abs(zeros / (848.0 * 480.0) - 0.05) < 0.003);
}

TEST_CASE("noise: a pixel's noise in one frame is uncorrelated with the next frame's", "[property]") {
  // The Gaussians are windows of one sequence (pixel_random.hpp): frames must read it at
  // different places, so that a pixel's errors over time are independent.
  Scene scene;
  scene.add_plane(Vec3(4.0, 0, 0), Vec3::UnitX());
  DepthNoise noise;
  noise.enabled = true;
  noise.dropout_prob = 0.0;
  DepthImage a(848, 480), b(848, 480);
  std::mt19937_64 rng(21);
  for (int pair = 0; pair < 4; ++pair) {
    REQUIRE(render(scene, kK, level_camera(), noise, rng, a) == Status::Ok);
    REQUIRE(render(scene, kK, level_camera(), noise, rng, b) == Status::Ok);
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (int v = 0; v < 480; ++v)
      for (int u = 0; u < 848; ++u) {
        const double ea = a.depth_mm(u, v) - 4000.0, eb = b.depth_mm(u, v) - 4000.0;
        sab += ea * eb;
        saa += ea * ea;
        sbb += eb * eb;
      }
    const double r = sab / std::sqrt(saa * sbb);
    INFO("frames " << 2 * pair << ", " << 2 * pair + 1 << ": correlation " << r);
    CHECK(std::abs(r) < 5.0 / std::sqrt(848.0 * 480.0));
  }
}

TEST_CASE("noise: pixel i takes the sequence's value offset + i, across the sequence's end") {
  // A wall, no dropouts: every pixel is to_mm(z + sigma(z) x) with x the sequence's value at
  // the frame's offset (the key's top 20 bits) + i. Keys placing the frame across the end of
  // the sequence (mid-row and at an odd pixel) and at its start; odd and even widths.
  auto key_offset = GENERATE(NormalSequence::kLength - 1000u, NormalSequence::kLength - 1u, 0u, 123457u);
  auto w = GENERATE(848, 37);
  const int h = 60;
  const std::uint64_t key = (static_cast<std::uint64_t>(key_offset) << 44) | 0x5A5Au;
  Scene scene;
  scene.add_plane(Vec3(3.0, 0, 0), Vec3::UnitX());
  const CameraIntrinsics k{430.0, 430.0, 0.5 * (w - 1), 0.5 * (h - 1)};
  DepthImage image(w, h);
  DepthNoise exact;
  std::mt19937_64 rng(1);
  REQUIRE(render(scene, k, level_camera(), exact, rng, image) == Status::Ok);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> z(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) z[static_cast<std::size_t>(v) * w + u] = image.exact_depth_m(u, v);
  DepthNoise noise;
  noise.enabled = true;
  noise.dropout_prob = 0.0;
  noise.edge_dropout_prob = 0.0;
  const double s = noise.sigma_m(1.0, k.fx);
  const NormalSequence& seq = NormalSequence::instance();
  for (SimdKernel kernel : {SimdKernel::Portable, SimdKernel::Avx2}) {
    if (!simd_kernel_available(kernel)) continue;
    std::vector<std::uint8_t> band(n);
    std::vector<float> rows(static_cast<std::size_t>(w));
    std::vector<std::int32_t> ints(2 * static_cast<std::size_t>(w));
    std::vector<std::uint16_t> mm(n);
    int hits = 0;
    CHECK(measure_depth(z.data(), w, h, noise, k.fx, key, band.data(), rows.data(), ints.data(),
                        mm.data(), hits, kernel) == 0);
    // The kernels' float expression (the values are multiples of 2^-12: exact in float).
    const float s_f = static_cast<float>(s);
    long wrong = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = static_cast<float>(seq.value(key_offset + static_cast<std::uint32_t>(i)));
      const float y = (z[i] + s_f * (z[i] * z[i]) * x) * 1000.0f + 0.5f;
      wrong += mm[i] != static_cast<std::uint16_t>(static_cast<std::int32_t>(y));
    }
    INFO("kernel " << static_cast<int>(kernel));
    CHECK(wrong == 0);
    CHECK(hits == static_cast<int>(n));
  }
}

TEST_CASE("noise: the float kernels' millimetres are within 1 mm of the double computation", "[property]") {
  // The depth buffer and the noise arithmetic are float; the model's reference is to_mm(z +
  // sigma(z) x) in double (z from the double ray cast, x the pixel's sequence value). Both
  // roundings (the depth to float, the noisy depth's float arithmetic) move a value by far less
  // than a millimetre, so a pixel may read 1 mm otherwise only when the double value lies within
  // a few float steps of a half millimetre: here < 0.2 % of the pixels (0.08 % measured at
  // 9.9 m, where the float step of the millimetres is largest).
  auto wall_m = GENERATE(0.5, 2.0, 5.0, 9.9);
  Scene scene;
  scene.add_plane(Vec3(wall_m, 0, 0), Vec3(1.0, 0.2, 0.1).normalized());  // depth varies
  PoseEstimate pose = level_camera();
  DepthNoise noise;
  noise.enabled = true;
  noise.dropout_prob = 0.0;
  noise.edge_dropout_prob = 0.0;
  DepthImage image(848, 480);
  std::mt19937_64 rng(31);
  REQUIRE(render(scene, kK, pose, noise, rng, image) == Status::Ok);
  const std::uint64_t key = std::mt19937_64(31)();
  const auto offset = static_cast<std::uint32_t>(key >> (64 - NormalSequence::kLengthBits));
  const NormalSequence& seq = NormalSequence::instance();
  const double s = noise.sigma_m(1.0, kK.fx);
  const Mat3 r = pose.q_wb.toRotationMatrix();
  const PreparedPrimitive wall = prepare(scene.primitive(0), pose.p_w);
  long differ = 0, far_off = 0, kept = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      const Vec3 d = r * Vec3(1.0, -(u - kK.cx) / kK.fx, -(v - kK.cy) / kK.fy);
      const double z = intersect(wall, d, 1e-6);  // double
      if (!(z >= noise.min_range_m && z <= noise.max_range_m)) continue;
      ++kept;
      const double x = seq.value(offset + static_cast<std::uint32_t>(v * 848 + u));
      const int expected = to_mm(z + s * (z * z) * x), got = image.depth_mm(u, v);
      differ += got != expected;
      far_off += std::abs(got - expected) > 1;
    }
  INFO("wall at " << wall_m << " m: " << differ << " of " << kept << " pixels differ");
  CHECK(kept > 848 * 480 / 2);
  CHECK(far_off == 0);
  CHECK(differ <= kept / 500);
}

TEST_CASE("noise: the same seed renders the same image, another seed another one") {
  Scene scene;
  scene.add_room(-1, 8, -4, 4, 3);
  scene.add_person(3.0, 0.5);
  DepthNoise noise;
  noise.enabled = true;
  DepthImage a(848, 480), b(848, 480), c(848, 480);
  std::mt19937_64 ra(42), rb(42), rc(43);
  REQUIRE(render(scene, kK, level_camera(), noise, ra, a) == Status::Ok);
  REQUIRE(render(scene, kK, level_camera(), noise, rb, b) == Status::Ok);
  REQUIRE(render(scene, kK, level_camera(), noise, rc, c) == Status::Ok);
  int same_ab = 0, same_ac = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      same_ab += a.depth_mm(u, v) == b.depth_mm(u, v);
      same_ac += a.depth_mm(u, v) == c.depth_mm(u, v);
    }
  CHECK(same_ab == 848 * 480);
  CHECK(same_ac < 848 * 480 / 2);
}

TEST_CASE("noise: data goes missing beside depth edges and beyond the range limits") {
  Scene scene;
  scene.add_plane(Vec3(6.0, 0, 0), Vec3::UnitX());
  scene.add_box(Vec3(2.0, 0.0, 1.2), Vec3(0.2, 1.0, 3.0));  // a post: edges at u = 424 -+ 107
  DepthNoise noise;
  noise.enabled = true;
  noise.dropout_prob = 0.0;
  noise.edge_dropout_prob = 1.0;
  noise.edge_band_px = 2;
  DepthImage image(848, 480);
  std::mt19937_64 rng(7);
  REQUIRE(render(scene, kK, level_camera(), noise, rng, image) == Status::Ok);
  // Find the left edge of the post in the exact depth, then check the band on the wall side.
  int edge = -1;
  for (int u = 0; u + 1 < 848; ++u)
    if (image.exact_depth_m(u, 240) > 5.0 && image.exact_depth_m(u + 1, 240) < 3.0) edge = u;
  REQUIRE(edge > 0);
  CHECK(image.depth_mm(edge, 240) == 0);
  CHECK(image.depth_mm(edge - 1, 240) == 0);
  CHECK(image.depth_mm(edge - 2, 240) > 0);
  CHECK(image.depth_mm(edge + 1, 240) > 0);  // the post itself keeps its depth

  noise.max_range_m = 5.0;
  REQUIRE(render(scene, kK, level_camera(), noise, rng, image) == Status::Ok);
  CHECK(image.depth_mm(10, 240) == 0);  // the wall at 6 m is beyond range
  CHECK(image.depth_mm(424, 240) > 0);
}

namespace {

// The band's definition, pixel by pixel: beside every horizontal and vertical depth edge of the
// exact depth, edge_band_px pixels on the far side.
std::vector<std::uint8_t> reference_band(const DepthImage& image, int band_px, double ratio) {
  const int w = image.width(), h = image.height();
  std::vector<std::uint8_t> band(static_cast<std::size_t>(w) * h, 0);
  auto edge = [&](double a, double b) {
    if (std::isinf(a) != std::isinf(b)) return true;
    if (std::isinf(a)) return false;
    return std::abs(a - b) > ratio * std::min(a, b);
  };
  auto mark = [&](int u, int v) {
    if (u >= 0 && u < w && v >= 0 && v < h) band[static_cast<std::size_t>(v) * w + u] = 1;
  };
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double d = image.exact_depth_m(u, v);
      if (u + 1 < w && edge(d, image.exact_depth_m(u + 1, v))) {
        const bool far = image.exact_depth_m(u + 1, v) > d;
        for (int k = 0; k < band_px; ++k) mark(far ? u + 1 + k : u - k, v);
      }
      if (v + 1 < h && edge(d, image.exact_depth_m(u, v + 1))) {
        const bool far = image.exact_depth_m(u, v + 1) > d;
        for (int k = 0; k < band_px; ++k) mark(u, far ? v + 1 + k : v - k);
      }
    }
  return band;
}

}  // namespace

TEST_CASE("noise: the missing data is exactly the band beside the depth edges") {
  Scene scene;
  scene.add_room(-1, 8, -4, 4, 3);
  scene.add_person(3.0, 0.5);
  scene.add_person(2.0, -0.4);
  scene.add_box(Vec3(4.0, -1.5, 0.5), Vec3(0.6, 0.8, 1.0), 0.4);
  scene.add_cylinder(5.0, 1.5, 0.0, 0.3, 2.0);
  auto band_px = GENERATE(0, 1, 2, 3);
  DepthNoise noise;
  noise.enabled = true;
  noise.subpixel = 0.0;  // exact depth where not dropped
  noise.dropout_prob = 0.0;
  noise.edge_dropout_prob = 1.0;
  noise.edge_band_px = band_px;
  DepthImage image(848, 480);
  std::mt19937_64 rng(8);
  RenderInfo info;
  REQUIRE(render(scene, kK, level_camera(), noise, rng, image, info) == Status::Ok);
  const auto band = reference_band(image, band_px, noise.edge_jump_ratio);
  int wrong = 0, dropped = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      const double z = image.exact_depth_m(u, v);
      const bool hit = std::isfinite(z);
      const bool in_band = band[static_cast<std::size_t>(v) * 848 + u] != 0;
      // Not dropped: the float depth's millimetres as the float kernels round them (within
      // 1 mm of to_mm(z); the test above bounds that).
      const float z_f = static_cast<float>(z);
      const int mm_f = static_cast<int>(z_f * 1000.0f + 0.5f);
      const int expected = !hit || in_band || z_f > static_cast<float>(noise.max_range_m) ? 0 : mm_f;
      wrong += image.depth_mm(u, v) != expected;
      dropped += hit && image.depth_mm(u, v) == 0;
    }
  CHECK(wrong == 0);
  CHECK(info.pixels_dropped == dropped);
  if (band_px > 0) CHECK(dropped > 1000);
}

TEST_CASE("noise: noise too large for the mm range reads 0 where negative, not as a dropout") {
  // sigma_z = 25 * 8 / (430 * 0.05) = 9.3 m at 5 m: some noisy depths fall below zero.
  Scene scene;
  scene.add_plane(Vec3(5.0, 0, 0), Vec3::UnitX());
  DepthNoise noise;
  noise.enabled = true;
  noise.subpixel = 8.0;
  noise.dropout_prob = 0.0;
  noise.edge_dropout_prob = 0.0;
  DepthImage image(848, 480);
  std::mt19937_64 rng(9);
  RenderInfo info;
  REQUIRE(render(scene, kK, level_camera(), noise, rng, image, info) == Status::Ok);
  int zeros = 0;
  double sum = 0.0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 848; ++u) {
      zeros += image.depth_mm(u, v) == 0;
      sum += image.depth_mm(u, v);
    }
  // P(5 + 9.3 N < 0) = P(N < -0.54) = 0.295.
  CHECK(std::abs(zeros / (848.0 * 480.0) - 0.295) < 0.01);
  CHECK(info.pixels_dropped == 0);
  CHECK(info.pixels_hit == 848 * 480);
  CHECK(sum > 0.0);
}

TEST_CASE("noise: every kernel measures the same image, bit for bit, as render() does") {
  // Odd width and height: rows start at odd pixel indices and end at odd columns (the vector
  // loops' remainders).
  auto size = GENERATE(std::make_pair(848, 480), std::make_pair(847, 481), std::make_pair(37, 5));
  auto config = GENERATE(0, 1, 2, 3);
  const int w = size.first, h = size.second;
  Scene scene;
  scene.add_room(-1, 8, -4, 4, 3);
  scene.add_person(3.0, 0.5);
  scene.add_person(1.2, -0.2);
  scene.add_box(Vec3(4.0, -1.5, 0.5), Vec3(0.6, 0.8, 1.0), 0.4);
  const CameraIntrinsics k{430.0, 430.0, 0.5 * (w - 1), 0.5 * (h - 1)};
  DepthNoise noise;
  noise.enabled = true;
  if (config == 1) noise.edge_band_px = 0;
  if (config == 2) noise.edge_band_px = 3, noise.dropout_prob = 0.2;
  if (config == 3) noise.subpixel = 8.0;  // noise beyond the mm range: the checked path
  DepthImage image(w, h);
  std::mt19937_64 rng(77);
  RenderInfo info;
  REQUIRE(render(scene, k, level_camera(), noise, rng, image, info) == Status::Ok);
  const std::uint64_t key = std::mt19937_64(77)();  // render()'s one draw

  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> exact(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) exact[static_cast<std::size_t>(v) * w + u] = image.exact_depth_m(u, v);
  auto measure = [&](SimdKernel kernel, const DepthNoise& nz, int& dropped, int& hits) {
    std::vector<std::uint8_t> band(n);
    std::vector<float> rows(static_cast<std::size_t>(w));
    std::vector<std::int32_t> ints(2 * static_cast<std::size_t>(w));
    std::vector<std::uint16_t> mm(n);
    dropped = measure_depth(exact.data(), w, h, nz, k.fx, key, band.data(), rows.data(),
                            ints.data(), mm.data(), hits, kernel);
    return mm;
  };
  int dropped_p = 0, hits_p = 0;
  const auto portable = measure(SimdKernel::Portable, noise, dropped_p, hits_p);
  int same = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) same += portable[static_cast<std::size_t>(v) * w + u] == image.depth_mm(u, v);
  CHECK(same == w * h);
  CHECK(dropped_p == info.pixels_dropped);
  CHECK(hits_p == info.pixels_hit);
  DepthNoise exact_noise = noise;
  exact_noise.enabled = false;
  // Counted, not compared as vectors: Catch would print 400 000 values on a failure.
  auto differing = [](const std::vector<std::uint16_t>& a, const std::vector<std::uint16_t>& b) {
    long d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d += a[i] != b[i];
    return d;
  };
  for (SimdKernel kernel : {SimdKernel::Avx2, SimdKernel::Auto}) {
    if (!simd_kernel_available(kernel)) {
      WARN("noise kernel " << static_cast<int>(kernel) << " not available on this CPU: not compared");
      continue;
    }
    int dropped = 0, hits = 0;
    CHECK(differing(measure(kernel, noise, dropped, hits), portable) == 0);
    CHECK(dropped == dropped_p);
    CHECK(hits == hits_p);
    int d0 = 0, h0 = 0, d1 = 0, h1 = 0;
    CHECK(differing(measure(kernel, exact_noise, d0, h0),
                    measure(SimdKernel::Portable, exact_noise, d1, h1)) == 0);
    CHECK(h0 == h1);
  }
}

TEST_CASE("noise: measuring in bands of rows gives measure_depth()'s image, whatever the bands") {
  // render() measures each band of rows as soon as it is rasterised (FrameMeasurer).
  auto step = GENERATE(1, 2, 7, 32, 1000);
  auto band_px = GENERATE(0, 1, 3);
  const int w = 211, h = 97;
  Scene scene;
  scene.add_room(-1, 8, -4, 4, 3);
  scene.add_person(2.0, 0.3);
  scene.add_box(Vec3(3.0, -1.0, 0.5), Vec3(0.6, 0.8, 1.0), 0.4);
  const CameraIntrinsics k{110.0, 110.0, 105.0, 48.0};
  DepthImage image(w, h);
  DepthNoise noise;
  noise.enabled = true;
  noise.edge_band_px = band_px;
  noise.dropout_prob = 0.05;
  std::mt19937_64 rng(5);
  REQUIRE(render(scene, k, level_camera(), noise, rng, image) == Status::Ok);
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<float> exact(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) exact[static_cast<std::size_t>(v) * w + u] = image.exact_depth_m(u, v);
  for (bool enabled : {true, false}) {
    noise.enabled = enabled;
    for (SimdKernel kernel : {SimdKernel::Portable, SimdKernel::Auto}) {
      std::vector<std::uint8_t> band_a(n), band_b(n);
      std::vector<float> rows_a(w), rows_b(w);
      std::vector<std::int32_t> ints_a(2 * w), ints_b(2 * w);
      std::vector<std::uint16_t> whole(n), banded(n);
      int hits = 0;
      const int dropped = measure_depth(exact.data(), w, h, noise, k.fx, 0xC0FFEEull << 20, band_a.data(),
                                        rows_a.data(), ints_a.data(), whole.data(), hits, kernel);
      FrameMeasurer m(exact.data(), w, h, noise, k.fx, 0xC0FFEEull << 20, band_b.data(), rows_b.data(),
                      ints_b.data(), banded.data(), kernel);
      for (int r = step; r < h + step; r += step) m.rows_ready(std::min(r, h));
      long differing = 0;
      for (std::size_t i = 0; i < n; ++i) differing += whole[i] != banded[i];
      INFO("step " << step << " band " << band_px << " noise " << enabled << " kernel " << static_cast<int>(kernel));
      CHECK(differing == 0);
      CHECK(m.dropped() == dropped);
      CHECK(m.hits() == hits);
      if (enabled) CHECK(dropped > 0);
    }
  }
}
