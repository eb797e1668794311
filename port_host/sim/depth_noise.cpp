#include "sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/pixel_random.hpp"

namespace dodge::sim {
namespace {

constexpr double kNoHitDepth = std::numeric_limits<double>::infinity();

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

// Step v of the edge marking: the edges right of row v's pixels and those between rows v and
// v + 1 mark the band on their far side (rows v - n + 1 .. v + n).
void mark_row_edges(const double* depth, int w, int h, int v, const DepthNoise& noise,
                    std::uint8_t* band, double* edge_scratch) {
  const double ratio = noise.edge_jump_ratio;
  const int n = noise.edge_band_px;
  auto mark = [&](int u, int row) {
    if (u >= 0 && u < w && row >= 0 && row < h) band[static_cast<std::size_t>(row) * w + u] = 1;
  };
  // flags[u]: 1 for an edge between u and u + 1, 2 for one between rows v and v + 1.
  double* flags = edge_scratch;
  const double* row = depth + static_cast<std::size_t>(v) * w;
  const double* below = row + w;
  // Branch-free flag loops (they vectorise); edges are rare, so the marking mostly skips.
  if (v + 1 < h) {
    for (int u = 0; u + 1 < w; ++u)
      flags[u] = edge_flag(row[u], row[u + 1], ratio) + 2.0 * edge_flag(row[u], below[u], ratio);
    flags[w - 1] = 2.0 * edge_flag(row[w - 1], below[w - 1], ratio);
  } else {
    for (int u = 0; u + 1 < w; ++u) flags[u] = edge_flag(row[u], row[u + 1], ratio);
    flags[w - 1] = 0.0;
  }
  for (int u = 0; u < w; ++u) {
    if (flags[u] == 0.0) continue;
    if (flags[u] != 2.0) {  // 1 or 3: an edge to the right
      const bool right_far = row[u + 1] > row[u];
      for (int k = 0; k < n; ++k) mark(right_far ? u + 1 + k : u - k, v);
    }
    if (flags[u] >= 2.0) {
      const bool below_far = below[u] > row[u];
      for (int k = 0; k < n; ++k) mark(u, below_far ? v + 1 + k : v - k);
    }
  }
}

struct RowNoise {
  const NormalTable* normal = nullptr;
  std::uint32_t edge_threshold = 0, dropout_threshold = 0;
  double sigma_per_z2 = 0.0, z_min = 0.0, z_max = 0.0;
  std::uint64_t key = 0;
};

// Pixels [i0, i0 + w) with the noise model; returns the dropped ones, counts hits.
int measure_row(const double* exact_m, const std::uint8_t* band, int i0, int w,
                const RowNoise& rn, std::uint16_t* depth_mm, int& hits) {
  int dropped = 0, hit = 0;
  // splitmix64's counter at pixel i0 - 1, advanced by one golden-ratio step per pixel
  // (pixel_random(key, i) for pixel i).
  std::uint64_t counter = rn.key + static_cast<std::uint64_t>(i0) * kGoldenGamma;
  for (int i = i0; i < i0 + w; ++i) {
    const double z = exact_m[i];
    counter += kGoldenGamma;
    if (!(z < kNoHitDepth)) {
      depth_mm[i] = 0;
      continue;
    }
    ++hit;
    const std::uint64_t r = mix64(counter);
    const bool out_of_range = z < rn.z_min || z > rn.z_max;
    const bool edge_drop =
        band[i] != 0 && static_cast<std::uint32_t>(r & 0xFFFFu) < rn.edge_threshold;
    const bool random_drop =
        static_cast<std::uint32_t>((r >> 16) & 0xFFFFFFu) < rn.dropout_threshold;
    // Bitwise or: no branches on random bits.
    if (out_of_range | edge_drop | random_drop) {
      depth_mm[i] = 0;
      ++dropped;
      continue;
    }
    const double n = rn.normal->normal(static_cast<std::uint32_t>(r >> 40));
    const double z_noisy = z + rn.sigma_per_z2 * (z * z) * n;
    // to_mm(z_noisy) without its upper clamp: z_noisy <= 65.535 gives at most 65535.
    const bool valid = z_noisy > 0.0 && z_noisy <= 65.535;
    const auto mm = static_cast<std::int32_t>((valid ? z_noisy : 0.0) * 1000.0 + 0.5);
    depth_mm[i] = valid ? static_cast<std::uint16_t>(mm < 1 ? 1 : mm) : std::uint16_t{0};
  }
  hits += hit;
  return dropped;
}

}  // namespace

int measure_depth(const double* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                  std::uint64_t key, std::uint8_t* band, double* edge_scratch,
                  std::uint16_t* depth_mm, int& hits) {
  const int pixels = w * h;
  hits = 0;
  if (!noise.enabled) {
    int hit = 0;
    for (int i = 0; i < pixels; ++i) {
      const double z = exact_m[i];
      // to_mm(z) in a branch-free form: z in (0, 65.535] gives a valid mm.
      const bool valid = z > 0.0 && z <= 65.535;
      const auto mm = static_cast<std::int32_t>((valid ? z : 0.0) * 1000.0 + 0.5);
      depth_mm[i] = valid ? static_cast<std::uint16_t>(mm < 1 ? 1 : mm) : std::uint16_t{0};
      hit += z < kNoHitDepth ? 1 : 0;
    }
    hits = hit;
    return 0;
  }
  RowNoise rn;
  rn.normal = &NormalTable::instance();
  rn.edge_threshold = threshold(noise.edge_dropout_prob, 16);
  rn.dropout_threshold = threshold(noise.dropout_prob, 24);
  rn.sigma_per_z2 = noise.sigma_m(1.0, f_px);
  rn.z_min = noise.min_range_m;
  rn.z_max = noise.max_range_m;
  rn.key = key;
  // Row by row while the rows are in cache: step s marks the edges of row s (rows s - n + 1 ..
  // s + n), after which row s - n + 1 has its final band and is measured. A band row is
  // cleared when it first becomes reachable (step r - n).
  const int n = noise.edge_band_px;
  const std::size_t ws = static_cast<std::size_t>(w);
  auto clear_band_row = [&](int r) {
    if (r >= 0 && r < h) std::fill(band + r * ws, band + (r + 1) * ws, std::uint8_t{0});
  };
  if (n == 0) std::fill(band, band + pixels, std::uint8_t{0});
  for (int r = 0; r < n; ++r) clear_band_row(r);
  int dropped = 0;
  const int lag = n > 0 ? n - 1 : 0;  // row s - lag is final after step s
  for (int s = 0; s < h + lag; ++s) {
    if (s < h && n > 0) {
      clear_band_row(s + n);
      mark_row_edges(exact_m, w, h, s, noise, band, edge_scratch);
    }
    const int r = s - lag;
    if (r >= 0) dropped += measure_row(exact_m, band, static_cast<int>(r * ws), w, rn, depth_mm, hits);
  }
  return dropped;
}

}  // namespace dodge::sim
