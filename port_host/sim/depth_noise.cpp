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
  const NormalTable* normal = nullptr;
  std::uint32_t edge_threshold = 0;
  double sigma_per_z2 = 0.0, z_min = 0.0, z_max = 0.0;
  std::uint64_t key = 0;
  // Every depth in [z_min, z_max] stays in (0.5 mm, 65.535 m] with any noise value: to_mm()'s
  // tests are not needed.
  bool in_encodable_range = false;
};

// Row scratch of measure_row().
struct RowScratch {
  double* normals;      // w
  double* hit;          // w: 1 for a hit (a double, so the depth loop vectorises)
  std::int32_t* mm;     // w
};

// Pixels [i0, i0 + w) with the noise model; returns the dropped ones, counts hits. In passes
// over the row: the Gaussians (scalar: hash and table; pixels 2j and 2j + 1 take the high and
// the middle 24 bits of pixel_random(key, j)); the noisy depths of the pixels in
// [z_min, z_max] (branch-free: the loop vectorises); then the sparse dropouts: the band's edge
// dropouts (band bytes set to 2 when dropped: the row's band is final) and the random ones
// from the gaps.
int measure_row(const double* exact_m, std::uint8_t* band, int i0, int w, const RowNoise& rn,
                DropoutGaps& gaps, const RowScratch& scratch, std::uint16_t* depth_mm,
                int& hits) {
  const double* z = exact_m + i0;
  std::uint8_t* b = band + i0;
  std::uint16_t* out = depth_mm + i0;
  double* __restrict normals = scratch.normals;
  double* __restrict hit_flag = scratch.hit;
  std::int32_t* __restrict mm = scratch.mm;
  const NormalTable& table = *rn.normal;
  auto middle = [](std::uint64_t r) { return static_cast<std::uint32_t>((r >> 16) & 0xFFFFFFu); };
  auto high = [](std::uint64_t r) { return static_cast<std::uint32_t>(r >> 40); };
  int u = 0;
  if (i0 & 1) {
    normals[0] = table.normal(middle(pixel_random(rn.key, static_cast<std::uint64_t>(i0) >> 1)));
    u = 1;
  }
  for (; u + 1 < w; u += 2) {
    const std::uint64_t r = pixel_random(rn.key, static_cast<std::uint64_t>(i0 + u) >> 1);
    normals[u] = table.normal(high(r));
    normals[u + 1] = table.normal(middle(r));
  }
  if (u < w) normals[u] = table.normal(high(pixel_random(rn.key, static_cast<std::uint64_t>(i0 + u) >> 1)));

  const double z_min = rn.z_min, z_max = rn.z_max, s = rn.sigma_per_z2;
  int hit = 0, kept = 0;
  if (rn.in_encodable_range) {
    for (int k = 0; k < w; ++k) {
      const double zk = z[k];
      const double keep = (zk >= z_min ? 1.0 : 0.0) * (zk <= z_max ? 1.0 : 0.0);
      // Kept: z itself (x 1); otherwise 0, also for +inf (clamped to z_max first, x 0).
      const double zc = (zk <= z_max ? zk : z_max) * keep;
      // to_mm(z + sigma_z N) without its tests (no noise value leaves (0.5 mm, 65.535 m]):
      // at least 1 when kept, 0 when not.
      mm[k] = static_cast<std::int32_t>((zc + s * (zc * zc) * normals[k]) * 1000.0 + keep * 0.5);
      hit_flag[k] = zk < kNoHitDepth ? 1.0 : 0.0;
    }
    for (int k = 0; k < w; ++k) {
      out[k] = static_cast<std::uint16_t>(mm[k]);
      kept += mm[k] != 0 ? 1 : 0;
    }
    double hits_in_row = 0.0;  // exact: a sum of at most w ones
    for (int k = 0; k < w; ++k) hits_in_row += hit_flag[k];
    hit = static_cast<int>(hits_in_row);
  } else {
    for (int k = 0; k < w; ++k) {
      const bool keep = z[k] >= z_min && z[k] <= z_max;
      out[k] = keep ? to_mm(z[k] + s * (z[k] * z[k]) * normals[k]) : std::uint16_t{0};
      kept += keep ? 1 : 0;
      hit += z[k] < kNoHitDepth ? 1 : 0;
    }
  }
  int dropped = hit - kept;  // the hits out of range
  auto kept_pixel = [&](int k) { return z[k] >= z_min && z[k] <= z_max; };
  // Edge dropouts: band pixels, eight bytes at a time (zero but beside edges).
  for (int k = 0; k < w; ++k) {
    if ((k & 7) == 0 && k + 8 <= w) {
      std::uint64_t word;
      std::memcpy(&word, b + k, sizeof word);
      if (word == 0) {
        k += 7;
        continue;
      }
    }
    if (b[k] == 0 || !kept_pixel(k)) continue;
    const auto draw = static_cast<std::uint32_t>(pixel_random(rn.key ^ kEdgeStream, i0 + k) >> 48);
    if (draw < rn.edge_threshold) {
      out[k] = 0;
      b[k] = 2;
      ++dropped;
    }
  }
  // Random dropouts of this row.
  for (std::int64_t i = gaps.next(); i < i0 + w; gaps.advance(), i = gaps.next()) {
    const int k = static_cast<int>(i - i0);
    if (kept_pixel(k) && b[k] != 2) {
      out[k] = 0;
      ++dropped;
    }
  }
  hits += hit;
  return dropped;
}

}  // namespace

int measure_depth(const double* exact_m, int w, int h, const DepthNoise& noise, double f_px,
                  std::uint64_t key, std::uint8_t* band, double* row_scratch,
                  std::int32_t* int_scratch, std::uint16_t* depth_mm, int& hits) {
  double* edge_flags = row_scratch;
  const RowScratch scratch{row_scratch + w, row_scratch + 2 * w, int_scratch};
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
      mark_row_edges(exact_m, w, h, s, noise, band, edge_flags);
    }
    const int r = s - lag;
    if (r >= 0)
      dropped += measure_row(exact_m, band, static_cast<int>(r * ws), w, rn, gaps, scratch,
                             depth_mm, hits);
  }
  return dropped;
}

}  // namespace dodge::sim
