#pragma once
// Parameters of the known-free space (free_space.hpp): its grid, how long a cell stays known
// free, the height band a column must be free in, and how densely the image is looked at.
#include "dodge/capacity.hpp"
#include "dodge/detect/detect_capacity.hpp"
#include "dodge/param/table.hpp"
#include "dodge/status.hpp"

namespace dodge {

// Slots per side of the known-free grid, at most (128 x 0.1 m = 12.8 m, the static map's window).
inline constexpr int kMaxFreeSpaceSide = 128;
inline constexpr double kMinFreeSpaceCellM = 0.02;
inline constexpr double kMaxFreeSpaceCellM = 1.0;

// Declared in free_space_params.def (name, default, unit, range, purpose; docs/parameters.md).
struct FreeSpaceParams {
#include "dodge/param/fields.inc"
#include "dodge/map/free_space_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, FreeSpaceParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/map/free_space_params.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range and the frontier's square (frontier_radius_m
// and a cell each side) fits in the window; else InvalidInput.
Status validate(const FreeSpaceParams& params);

}  // namespace dodge
