#include "dodge/detect/u_depth_map.hpp"

#include <algorithm>

namespace dodge {
namespace {

int log2_of(int power_of_two) {
  int s = 0;
  while ((1 << s) < power_of_two) ++s;
  return s;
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
  // so the pixel loops store and increment without a branch on kOutside.
  stride_ = bins_ + 1;
  std::fill(counts_, counts_ + columns_ * stride_, std::uint16_t{0});

  // Histogram: one table load, one store and one increment per pixel.
  const std::uint8_t* lut = bins.table();
  // Locals throughout: the uint8 stores may alias anything, members would be reloaded.
  const int width = image.width, height = image.height;
  // kOutside (0xFF) > bins_: min() gives the spare cell, which pixel_bin_ holds for no bin. By
  // value: a reference to a local could alias the uint8 stores and be reloaded per pixel.
  const unsigned spare = static_cast<unsigned>(bins_);
  auto cell_of = [spare](std::uint8_t b) {
    return static_cast<std::uint8_t>(std::min<unsigned>(b, spare));
  };
  const long stride = image.stride;
  const std::uint16_t* data = image.data;
  std::uint16_t* counts = counts_;
  std::uint8_t* pixel_bin = pixel_bin_;
  int* cell = column_cell_;
  for (int u = 0; u < width; ++u) cell[u] = (u >> shift) * stride_;
  // The ground test only matters below the horizon: rows looking up or level have none.
  const bool ground_on = ground.enabled();
  const double* column_term = ground.column_terms();
  const double ground_mm = ground.threshold_mm();
  double max_column_term = 0.0, min_column_term = 0.0;
  for (int u = 0; u < width; ++u) {
    max_column_term = std::max(max_column_term, column_term[u]);
    min_column_term = std::min(min_column_term, column_term[u]);
  }
  // The deepest in-range depth: in a row where every (row_term + column_term) t < 0, d t falls
  // with d and with t (rounding keeps that order), so when far_mm * t_min does not pass the
  // ground test, no pixel of the row does and the row skips it (rows down to the floor at far_m).
  const double far_mm = bins.last_mm();
  for (int v = 0; v < height; ++v) {
    const std::uint16_t* row = data + v * stride;
    std::uint8_t* bin_row = pixel_bin + v * width;
    const double row_term = ground_on ? ground.row_term(v) : 0.0;
    if (ground_on && row_term + max_column_term < 0.0 &&
        far_mm * (row_term + min_column_term) < ground_mm) {
      for (int u = 0; u < width; ++u) {
        const std::uint16_t mm = row[u];
        const bool is_ground = mm * (row_term + column_term[u]) < ground_mm;
        const std::uint8_t b = cell_of(is_ground ? DepthBins::kOutside : lut[mm]);
        bin_row[u] = b;
        ++counts[cell[u] + b];
      }
      continue;
    }
    // Two pixels an iteration: the loop's own instructions are a third of a pixel's.
    int u = 0;
    for (; u + 1 < width; u += 2) {
      const std::uint8_t b0 = cell_of(lut[row[u]]), b1 = cell_of(lut[row[u + 1]]);
      bin_row[u] = b0;
      bin_row[u + 1] = b1;
      ++counts[cell[u] + b0];
      ++counts[cell[u + 1] + b1];
    }
    for (; u < width; ++u) {
      const std::uint8_t b = cell_of(lut[row[u]]);
      bin_row[u] = b;
      ++counts[cell[u] + b];
    }
  }
  // Every in-range pixel was counted once (cheaper than a counter in the pixel loops).
  int in_range = 0;
  for (int c = 0; c < columns_; ++c)
    for (int b = 0; b < bins_; ++b) in_range += counts[c * stride_ + b];
  pixels_in_range_ = in_range;

  // Eq. 1, per column group; capped because no surface can show more rows than the image has.
  const double cap = params.poi_max_column_fraction * image.height * group_;
  for (int b = 0; b < bins_; ++b) {
    const double t_poi = group_ * fx * params.obstacle_height_threshold_m / bins.center_m(b);
    threshold_[b] = std::min(t_poi, cap);
    candidate_threshold_[b] = params.candidate_fraction * threshold_[b];
  }
  int poi = 0;
  for (int c = 0; c < columns_; ++c) {
    for (int b = 0; b < bins_; ++b) {
      const int n = counts_[c * stride_ + b];
      const bool is = n > threshold_[b];
      poi_[c * bins_ + b] = is ? kPoi : (n > candidate_threshold_[b] ? kCandidate : kNone);
      poi += is ? 1 : 0;
    }
  }
  poi_cells_ = poi;
}

}  // namespace dodge
