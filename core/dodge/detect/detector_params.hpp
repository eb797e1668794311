#pragma once
// Parameters of the U-depth obstacle detector (paper §III-A), declared in detector_params.def
// (name, default, unit, range, purpose; docs/parameters.md lists them). Defaults suit a D435 at
// 848x480 or 640x480 and people at 1-5 m.
#include "dodge/detect/detect_capacity.hpp"
#include "dodge/param/table.hpp"
#include "dodge/status.hpp"

namespace dodge {

// Image columns per U-map column at most (a power of two up to this).
inline constexpr int kMaxColumnGroup = 8;
// Empty bins a region may bridge at most (bin_gap).
inline constexpr int kMaxBinGap = 4;

struct DetectorParams {
#include "dodge/param/fields.inc"
#include "dodge/detect/detector_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, DetectorParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/detect/detector_params.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range, near_m < far_m, the bins number at most
// kMaxDepthBins, column_group is a power of two and front_quantile < back_quantile; else
// InvalidInput.
Status validate(const DetectorParams& params);

}  // namespace dodge
