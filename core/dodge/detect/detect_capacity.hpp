#pragma once
// Compile-time capacities of the U-depth detector's buffers (all members of UDepthDetector).
#include "dodge/capacity.hpp"

namespace dodge {

inline constexpr int kMaxDepthBins = 96;             // U-map rows (depth bins)
inline constexpr int kMaxUMapColumns = kMaxImageWidth;  // column_group = 1 at 848 px
inline constexpr int kMaxUMapCells = kMaxUMapColumns * kMaxDepthBins;
// POI runs (maximal vertical stretches of POI bins in one U-map column): at most every other
// bin of every column, so labelling can never run out of room.
inline constexpr int kMaxPoiRuns = kMaxUMapColumns * ((kMaxDepthBins + 1) / 2);
inline constexpr int kMaxRegionCandidates = 64;      // regions measured per frame (nearest kept)
inline constexpr double kMaxFarLimitM = 10.0;        // far_m: the fine depth histogram's span
inline constexpr int kFineBinMm = 10;                // fine range histogram: 1 cm bins
// Horizontal range reaches depth x sqrt(1 + tan^2) <= 1.5 far_m for FOVs up to 96 degrees;
// beyond falls in the last bin.
inline constexpr int kMaxFineBins =
    static_cast<int>(1.5 * kMaxFarLimitM * 1000.0) / kFineBinMm + 1;

}  // namespace dodge
