#pragma once
// Parameters of the static map (static_map.hpp): its grid, when a cell counts, how long it is
// kept and when free space clears it.
#include "dodge/param/table.hpp"
#include "dodge/status.hpp"

namespace dodge {

// Slots per side of the map's window: the grid is a kMaxStaticMapSide² ring-indexed array.
inline constexpr int kMaxStaticMapSide = 128;
// Cell sizes the map accepts: integer cell keys stay far inside int32 for any position it
// accepts (static_map.hpp), and a cell stays smaller than the obstacles it stands for.
inline constexpr double kMinStaticMapCellM = 0.02;
inline constexpr double kMaxStaticMapCellM = 2.0;
// Height slabs per cell (a bit mask): a lintel over a door, a shelf or a table top occupies
// only its own slabs, so the space under or over it stays free.
inline constexpr int kStaticMapSlabs = 16;
// Thickest slab the map accepts.
inline constexpr double kMaxStaticMapSlabM = 2.0;

// Declared in static_map_params.def (name, default, unit, range, purpose; docs/parameters.md).
struct StaticMapParams {
#include "dodge/param/fields.inc"
#include "dodge/map/static_map_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, StaticMapParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/map/static_map_params.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range; else InvalidInput.
Status validate(const StaticMapParams& params);

}  // namespace dodge
