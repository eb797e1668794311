#pragma once
// The depth bins of one U-map column that show a structure detection's surface: what the
// static map inserts (static_map_insert.cpp) and what mapped_structure_fraction looks up.
//
// A surface is a run of adjacent candidate cells (U-map is_candidate: above
// candidate_fraction x T_POI, eq. 1) with bin centres in the detection's depth range, kept
// when it holds a POI or when its counts together exceed T_POI of its nearest bin. The second
// case is a wall seen at grazing incidence by a tilted camera (an MAV accelerating or turning
// at 1-2 m/s^2 pitches or rolls 5-12 degrees): the column's rows meet the wall at distances
// spread over half a metre or more, so its pixels fill several bins, none of them to T_POI.
#include <cstdint>

#include "dodge/detect/depth_bins.hpp"
#include "dodge/detect/u_depth_map.hpp"

namespace dodge::map_detail {

// Sets surface[b] to 1 for the bins of column col in the surfaces described above (centres
// within [near_m, far_m]), 0 for the others, for b < u_map.bins(); returns how many are set.
inline int surface_bins(const UDepthMap& u_map, const DepthBins& bins, int col, double near_m,
                        double far_m, std::uint8_t* surface) {
  const int n = u_map.bins();
  auto member = [&](int b) {
    const double depth_m = bins.center_m(b);
    return depth_m >= near_m && depth_m <= far_m && u_map.is_candidate(col, b);
  };
  int set = 0;
  for (int b = 0; b < n;) {
    if (!member(b)) {
      surface[b++] = 0;
      continue;
    }
    int last = b;
    bool poi = u_map.is_poi(col, b);
    long pixels = u_map.count(col, b);
    while (last + 1 < n && member(last + 1)) {
      ++last;
      poi = poi || u_map.is_poi(col, last);
      pixels += u_map.count(col, last);
    }
    const std::uint8_t keep = poi || pixels > u_map.poi_threshold(b) ? 1 : 0;
    for (int bb = b; bb <= last; ++bb) surface[bb] = keep;
    set += keep * (last - b + 1);
    b = last + 1;
  }
  return set;
}

}  // namespace dodge::map_detail
