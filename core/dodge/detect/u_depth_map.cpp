#include "dodge/detect/u_depth_map.hpp"

#include <algorithm>
#include <cmath>

namespace dodge {
namespace {

int log2_of(int power_of_two) {
  int s = 0;
  while ((1 << s) < power_of_two) ++s;
  return s;
}

// One row of the histogram, G image columns a U-map column (G a template argument: the
// column's pixels unrolled, its cells addressed from one pointer, no per-pixel column table).
// Each pixel: its depth, its cell (one table load: the spare cell for no bin), the store of the
// cell into pixel_bins and one increment. Plain rows need nothing else; in a row where the
// ground test can pass (kGround), a ground pixel takes the no-bin cell (a select, not a branch:
// floor and obstacle pixels alternate along a row).
template <int G, bool kGround>
void count_row(const std::uint16_t* row, int width, const std::uint8_t* cell_of,
               std::uint8_t* bin_row, std::uint16_t* counts, int stride, double row_term,
               const double* column_term, double ground_mm) {
  const auto no_bin = static_cast<std::uint8_t>(stride - 1);  // the column's spare cell
  auto pixel = [&](int u, std::uint16_t* column) {
    const std::uint16_t mm = row[u];
    std::uint8_t b = cell_of[mm];
    if (kGround) {
      // GroundFilter's test, as it was per pixel: d (row term + column term) < threshold.
      const bool is_ground = mm * (row_term + column_term[u]) < ground_mm;
      b = is_ground ? no_bin : b;
    }
    bin_row[u] = b;
    ++column[b];
  };
  int u = 0;
  // Two column groups an iteration, each with its own cell pointer (no per-pixel offset add):
  // the loop's own instructions are a sixth of a pixel's.
  std::uint16_t* even = counts;
  std::uint16_t* odd = counts + stride;
  for (; u + 2 * G <= width; u += 2 * G, even += 2 * stride, odd += 2 * stride) {
    for (int k = 0; k < G; ++k) pixel(u + k, even);
    for (int k = 0; k < G; ++k) pixel(u + G + k, odd);
  }
  for (; u < width; ++u) pixel(u, counts + (u / G) * stride);  // the last one or two groups
}

template <bool kGround>
using RowCounter = void (*)(const std::uint16_t*, int, const std::uint8_t*, std::uint8_t*,
                            std::uint16_t*, int, double, const double*, double);

template <bool kGround>
RowCounter<kGround> row_counter(int group) {
  switch (group) {
    case 1: return count_row<1, kGround>;
    case 2: return count_row<2, kGround>;
    case 4: return count_row<4, kGround>;
    default: return count_row<8, kGround>;  // validate(DetectorParams): 1, 2, 4 or 8
  }
}

// n > threshold for a count n and a threshold x in [0, 65535]: n > floor(x).
std::int32_t integer_threshold(double x) {
  return static_cast<std::int32_t>(std::floor(std::min(x, 65535.0)));
}

}  // namespace

int UDepthMap::last_u(int col) const {
  return std::min(image_width_ - 1, col * group_ + group_ - 1);
}

void UDepthMap::build(const DepthImageView& image, const DepthBins& bins,
                      const GroundFilter& ground, const DetectorParams& params, double fx) {
  group_ = params.column_group;
  const int shift = log2_of(group_);
  image_width_ = image.width;
  columns_ = (image.width + group_ - 1) / group_;
  bins_ = bins.count();
  // Each U-map column has a spare last cell (stride bins_ + 1) that counts the pixels of no bin,
  // so the pixel loops store and increment without a branch on them.
  stride_ = bins_ + 1;
  std::fill(counts_, counts_ + columns_ * stride_, std::uint16_t{0});
  for (int u = 0; u < image.width; ++u) column_cell_[u] = (u >> shift) * stride_;

  // The ground test only matters below the horizon: rows looking up or level have none.
  const bool ground_on = ground.enabled();
  const double* column_term = ground.column_terms();
  const double ground_mm = ground.threshold_mm();
  double max_column_term = 0.0, min_column_term = 0.0;
  for (int u = 0; u < image.width; ++u) {
    max_column_term = std::max(max_column_term, column_term[u]);
    min_column_term = std::min(min_column_term, column_term[u]);
  }
  // The deepest in-range depth: in a row where every (row_term + column_term) t < 0, d t falls
  // with d and with t (rounding keeps that order), so when far_mm * t_min does not pass the
  // ground test, no pixel of the row does and the row skips it (rows down to the floor at far_m).
  const double far_mm = bins.last_mm();
  const RowCounter<false> plain_row = row_counter<false>(group_);
  const RowCounter<true> ground_row = row_counter<true>(group_);
  for (int v = 0; v < image.height; ++v) {
    const std::uint16_t* row = image.data + v * image.stride;
    std::uint8_t* bin_row = pixel_bin_ + v * image.width;
    const double row_term = ground_on ? ground.row_term(v) : 0.0;
    const bool test_ground = ground_on && row_term + max_column_term < 0.0 &&
                             far_mm * (row_term + min_column_term) < ground_mm;
    (test_ground ? ground_row : plain_row)(row, image.width, bins.cell_table(), bin_row, counts_,
                                           stride_, row_term, column_term, ground_mm);
  }
  // Every in-range pixel was counted once (cheaper than a counter in the pixel loops).
  int in_range = 0;
  for (int c = 0; c < columns_; ++c)
    for (int b = 0; b < bins_; ++b) in_range += counts_[c * stride_ + b];
  pixels_in_range_ = in_range;

  // Eq. 1, per column group; capped because no surface can show more rows than the image has.
  const double cap = params.poi_max_column_fraction * image.height * group_;
  for (int b = 0; b < bins_; ++b) {
    const double t_poi = group_ * fx * params.obstacle_height_threshold_m / bins.center_m(b);
    threshold_[b] = std::min(t_poi, cap);
    candidate_threshold_[b] = params.candidate_fraction * threshold_[b];
    poi_count_[b] = integer_threshold(threshold_[b]);
    candidate_count_[b] = integer_threshold(candidate_threshold_[b]);
  }
  // Counts against integer thresholds: a cell is kNone (0) + 1 above the candidate threshold
  // + 1 above T_POI (the candidate fraction is below 1, so a POI passes both), a loop that
  // vectorises.
  static_assert(kNone == 0 && kCandidate == 1 && kPoi == 2, "the sum of two tests");
  int poi = 0;
  const int columns = columns_, bins_per_column = bins_;  // locals: the uint8 stores alias members
  const std::int32_t* poi_count = poi_count_;
  const std::int32_t* candidate_count = candidate_count_;
  for (int c = 0; c < columns; ++c) {
    const std::uint16_t* n = counts_ + c * stride_;
    std::uint8_t* cell = poi_ + c * bins_per_column;
    for (int b = 0; b < bins_per_column; ++b) {
      const int is_poi = n[b] > poi_count[b] ? 1 : 0;
      cell[b] = static_cast<std::uint8_t>(is_poi + (n[b] > candidate_count[b] ? 1 : 0));
      poi += is_poi;
    }
  }
  poi_cells_ = poi;
}

}  // namespace dodge
