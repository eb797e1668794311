#pragma once
// The U-depth map (Oleynikova et al. 2015; paper §III-A-1): for every group of image columns a
// histogram of pixel depths over the DepthBins, and the points of interest (POI): cells whose
// count exceeds T_POI = f T_ho / d_bin (eq. 1), scaled by the number of columns per group,
// and the candidate cells (above candidate_fraction x T_POI) that may join a POI's region.
// Readable for visualisation through count(), is_poi(), is_candidate() and poi_threshold().
#include <cstdint>

#include "dodge/detect/depth_bins.hpp"
#include "dodge/detect/detect_capacity.hpp"
#include "dodge/detect/ground_filter.hpp"
#include "dodge/types.hpp"

namespace dodge {

class UDepthMap {
 public:
  // Fills the histogram and the POI mask from `image` (already validated; width within
  // kMaxUMapColumns * column_group), leaving out the ground's pixels. fx is eq. 1's f.
  void build(const DepthImageView& image, const DepthBins& bins, const GroundFilter& ground,
             const DetectorParams& params, double fx);

  int columns() const { return columns_; }
  int bins() const { return bins_; }
  int column_group() const { return group_; }
  // Image columns [first_u(col), last_u(col)] make U-map column col.
  int first_u(int col) const { return col * group_; }
  int last_u(int col) const;
  int count(int col, int bin) const { return counts_[col * stride_ + bin]; }
  bool is_poi(int col, int bin) const { return poi_[col * bins_ + bin] == kPoi; }
  // A POI or a candidate cell.
  bool is_candidate(int col, int bin) const { return poi_[col * bins_ + bin] != kNone; }
  double poi_threshold(int bin) const { return threshold_[bin]; }
  int poi_cells() const { return poi_cells_; }
  // The bin each pixel was counted in, bins() (the spare cell, see column_cells()) for no data,
  // out of range or ground.
  const std::uint8_t* pixel_bins_row(int v) const { return pixel_bin_ + v * image_width_; }
  int pixel_bins_stride() const { return image_width_; }  // from one row of them to the next
  int pixels_in_range() const { return pixels_in_range_; }
  // Image column u -> the first cell of its U-map column in a layout of bins() + 1 cells a
  // column, the last one for pixels of no bin (index min(bin, bins())).
  const int* column_cells() const { return column_cell_; }

 private:
  static constexpr std::uint8_t kNone = 0, kCandidate = 1, kPoi = 2;
  int columns_ = 0;
  int bins_ = 0;
  int stride_ = 1;  // of counts_: bins_ + 1, the last cell of a column counting no-bin pixels
  int group_ = 1;
  int image_width_ = 0;
  int poi_cells_ = 0;
  int pixels_in_range_ = 0;
  double threshold_[kMaxDepthBins]{};
  // At most 480 rows x 8 columns per cell.
  std::uint16_t counts_[kMaxUMapColumns * (kMaxDepthBins + 1)]{};
  int column_cell_[kMaxImageWidth]{};  // image column u -> its U-map column's first cell
  std::uint8_t poi_[kMaxUMapCells]{};  // kNone, kCandidate or kPoi
  std::uint8_t pixel_bin_[kMaxImagePixels]{};
  double candidate_threshold_[kMaxDepthBins]{};
  // The thresholds for integer counts: n > x exactly when n > floor(x).
  std::int32_t poi_count_[kMaxDepthBins]{};
  std::int32_t candidate_count_[kMaxDepthBins]{};
};

}  // namespace dodge
