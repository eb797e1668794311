#pragma once
// Grouping of the U-map's points of interest into regions (paper §III-A-1, "grouped with other
// candidate points in their neighbourhood"): run-based connected-component labelling. Each
// U-map column's POI cells form vertical runs of bins; runs of neighbouring columns whose bin
// ranges touch (8-connectivity, widened by bin_gap) are joined with a union-find whose roots
// are always the smallest run index, so the labelling is bounded (kMaxPoiRuns can never
// overflow) and deterministic. Regions are numbered in order of their leftmost run.
#include <cstdint>

#include "dodge/detect/detect_capacity.hpp"
#include "dodge/detect/u_depth_map.hpp"

namespace dodge {

// A U-map bounding box: columns [col_left, col_right], bins [bin_top, bin_bottom] (top =
// nearest, as the paper draws the U-map with depth growing downwards).
struct URegion {
  int col_left = 0, col_right = 0;
  int bin_top = 0, bin_bottom = 0;
  int pixels = 0;  // pixels counted in the region's cells
  int cells = 0;   // POI and candidate cells
};

struct PoiRun {
  std::int16_t col = 0;
  std::uint8_t bin_lo = 0, bin_hi = 0;  // inclusive
  int pixels = 0;
  bool has_poi = false;
};

class PoiGrouping {
 public:
  void group(const UDepthMap& map, int bin_gap);

  int region_count() const { return region_count_; }
  const URegion& region(int i) const { return regions_[i]; }
  int run_count() const { return run_count_; }
  const PoiRun& run(int i) const { return runs_[i]; }
  // The region of run i, or -1 when its component holds no POI.
  int region_of_run(int i) const { return run_region_[i]; }

 private:
  int find(int i);
  void unite(int a, int b);

  int run_count_ = 0;
  int region_count_ = 0;
  PoiRun runs_[kMaxPoiRuns]{};
  int parent_[kMaxPoiRuns]{};
  bool root_has_poi_[kMaxPoiRuns]{};
  int run_region_[kMaxPoiRuns]{};
  int column_begin_[kMaxUMapColumns + 1]{};  // runs of column c: [begin[c], begin[c + 1])
  URegion regions_[kMaxPoiRuns]{};
};

}  // namespace dodge
