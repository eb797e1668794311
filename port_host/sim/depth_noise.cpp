#include "sim/depth_noise.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "sim/pixel_random.hpp"

namespace dodge::sim {
namespace {

constexpr double kNoHitDepth = std::numeric_limits<double>::infinity();
constexpr double kMaxNormal = 5.43;  // |NormalTable::normal()| <= 5.42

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
    // Four flags at a time: +0.0 is all zero bits.
    if ((u & 3) == 0 && u + 4 <= w) {
      std::uint64_t bits[4];
      std::memcpy(bits, flags + u, sizeof bits);
      if ((bits[0] | bits[1] | bits[2] | bits[3]) == 0) {
        u += 3;
        continue;
      }
    }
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

// Streams of one frame, all from its key: the Gaussians (two per 64-bit value: pixels 2j and
// 2j + 1 share value j of stream 0), the edge dropouts (stream 1, drawn only in the band) and
// the random dropouts (stream 2, one value per dropout: the gaps between dropped pixels).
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
  // True when pixel i (visited in increasing order, each once) is dropped.
  bool dropped(std::int64_t i) {
    if (i != next_) return false;
    next_ += 1 + gap();
    return true;
  }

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
  const NormalTable* normal = nullptr;
  std::uint32_t edge_threshold = 0;
  double sigma_per_z2 = 0.0, z_min = 0.0, z_max = 0.0;
  std::uint64_t key = 0;
  // Every depth in [z_min, z_max] stays in (0.5 mm, 65.535 m] with any noise value: to_mm()'s
  // tests are not needed.
  bool in_encodable_range = false;
};

// One pixel: 0 (no hit, dropped) or its noisy depth in mm, from its 24 Gaussian bits.
inline void measure_pixel(const double* exact_m, const std::uint8_t* band, int i,
                          std::uint32_t bits, const RowNoise& rn, DropoutGaps& gaps,
                          std::uint16_t* depth_mm, int& hit, int& dropped) {
  const bool random_drop = gaps.dropped(i);
  const double z = exact_m[i];
  if (!(z < kNoHitDepth)) {
    depth_mm[i] = 0;
    return;
  }
  ++hit;
  const bool edge_drop =
      band[i] != 0 &&
      static_cast<std::uint32_t>(pixel_random(rn.key ^ kEdgeStream, i) >> 48) < rn.edge_threshold;
  if (z < rn.z_min || z > rn.z_max || edge_drop || random_drop) {
    depth_mm[i] = 0;
    ++dropped;
    return;
  }
  const double z_noisy = z + rn.sigma_per_z2 * (z * z) * rn.normal->normal(bits);
  if (rn.in_encodable_range) {
    depth_mm[i] = static_cast<std::uint16_t>(static_cast<std::int32_t>(z_noisy * 1000.0 + 0.5));
    return;
  }
  depth_mm[i] = to_mm(z_noisy);
}

// Pixels [i0, i0 + w) with the noise model; returns the dropped ones, counts hits. Pixels 2j
// and 2j + 1 take the high and the middle 24 bits of pixel_random(key, j).
int measure_row(const double* exact_m, const std::uint8_t* band, int i0, int w,
                const RowNoise& rn, DropoutGaps& gaps, std::uint16_t* depth_mm, int& hits) {
  int dropped = 0, hit = 0;
  int i = i0;
  const int end = i0 + w;
  auto bits_of = [](std::uint64_t r, int odd) {
    return static_cast<std::uint32_t>(odd ? (r >> 16) & 0xFFFFFFu : r >> 40);
  };
  if (i & 1) {
    measure_pixel(exact_m, band, i, bits_of(pixel_random(rn.key, i >> 1), 1), rn, gaps, depth_mm,
                  hit, dropped);
    ++i;
  }
  for (; i + 1 < end; i += 2) {
    const std::uint64_t r = pixel_random(rn.key, static_cast<std::uint64_t>(i) >> 1);
    measure_pixel(exact_m, band, i, bits_of(r, 0), rn, gaps, depth_mm, hit, dropped);
    measure_pixel(exact_m, band, i + 1, bits_of(r, 1), rn, gaps, depth_mm, hit, dropped);
  }
  if (i < end)
    measure_pixel(exact_m, band, i, bits_of(pixel_random(rn.key, i >> 1), 0), rn, gaps, depth_mm,
                  hit, dropped);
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
  rn.sigma_per_z2 = noise.sigma_m(1.0, f_px);
  rn.z_min = noise.min_range_m;
  rn.z_max = noise.max_range_m;
  rn.key = key;
  // z - s z^2 x and z + s z^2 x over [z_min, z_max] and |x| <= kMaxNormal: the lower one is
  // concave (least at an end), the upper one increasing.
  auto low = [&](double z) { return z - rn.sigma_per_z2 * z * z * kMaxNormal; };
  rn.in_encodable_range = low(rn.z_min) > 0.0005 && low(rn.z_max) > 0.0005 &&
                          rn.z_max + rn.sigma_per_z2 * rn.z_max * rn.z_max * kMaxNormal < 65.535;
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
  DropoutGaps gaps(noise.dropout_prob, key, pixels);
  int dropped = 0;
  const int lag = n > 0 ? n - 1 : 0;  // row s - lag is final after step s
  for (int s = 0; s < h + lag; ++s) {
    if (s < h && n > 0) {
      clear_band_row(s + n);
      mark_row_edges(exact_m, w, h, s, noise, band, edge_scratch);
    }
    const int r = s - lag;
    if (r >= 0) dropped += measure_row(exact_m, band, static_cast<int>(r * ws), w, rn, gaps, depth_mm, hits);
  }
  return dropped;
}

}  // namespace dodge::sim
