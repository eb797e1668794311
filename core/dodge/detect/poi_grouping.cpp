#include "dodge/detect/poi_grouping.hpp"

#include <algorithm>

namespace dodge {

int PoiGrouping::find(int i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

void PoiGrouping::unite(int a, int b) {
  a = find(a);
  b = find(b);
  if (a == b) return;
  if (a < b) parent_[b] = a;
  else parent_[a] = b;
}

void PoiGrouping::group(const UDepthMap& map, int bin_gap) {
  // 1. Runs, column by column.
  run_count_ = 0;
  for (int c = 0; c < map.columns(); ++c) {
    column_begin_[c] = run_count_;
    int b = 0;
    while (b < map.bins()) {
      if (!map.is_candidate(c, b)) {
        ++b;
        continue;
      }
      PoiRun run;
      run.col = static_cast<std::int16_t>(c);
      run.bin_lo = static_cast<std::uint8_t>(b);
      while (b < map.bins() && map.is_candidate(c, b)) {
        run.has_poi = run.has_poi || map.is_poi(c, b);
        run.pixels += map.count(c, b++);
      }
      run.bin_hi = static_cast<std::uint8_t>(b - 1);
      parent_[run_count_] = run_count_;
      runs_[run_count_++] = run;
    }
  }
  column_begin_[map.columns()] = run_count_;

  // 2. Join runs of neighbouring columns whose bins touch.
  const int reach = 1 + bin_gap;
  for (int c = 1; c < map.columns(); ++c) {
    for (int i = column_begin_[c]; i < column_begin_[c + 1]; ++i) {
      for (int j = column_begin_[c - 1]; j < column_begin_[c]; ++j) {
        if (runs_[i].bin_lo <= runs_[j].bin_hi + reach && runs_[j].bin_lo <= runs_[i].bin_hi + reach)
          unite(i, j);
      }
    }
  }

  // 3. Regions in order of their first (leftmost, then nearest) run; only those with a POI.
  for (int i = 0; i < run_count_; ++i) root_has_poi_[i] = false;
  for (int i = 0; i < run_count_; ++i)
    if (runs_[i].has_poi) root_has_poi_[find(i)] = true;
  region_count_ = 0;
  for (int i = 0; i < run_count_; ++i) {
    const int root = find(i);
    if (!root_has_poi_[root]) {
      run_region_[i] = -1;
      continue;
    }
    if (root == i) {
      URegion r;
      r.col_left = r.col_right = runs_[i].col;
      r.bin_top = runs_[i].bin_lo;
      r.bin_bottom = runs_[i].bin_hi;
      run_region_[i] = region_count_;
      regions_[region_count_++] = r;
    } else {
      run_region_[i] = run_region_[root];  // root < i: already numbered
    }
    URegion& r = regions_[run_region_[i]];
    r.col_left = std::min<int>(r.col_left, runs_[i].col);
    r.col_right = std::max<int>(r.col_right, runs_[i].col);
    r.bin_top = std::min<int>(r.bin_top, runs_[i].bin_lo);
    r.bin_bottom = std::max<int>(r.bin_bottom, runs_[i].bin_hi);
    r.pixels += runs_[i].pixels;
    r.cells += runs_[i].bin_hi - runs_[i].bin_lo + 1;
  }
}

}  // namespace dodge
