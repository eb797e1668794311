#pragma once
// Parameters of the route planner (route_planner.hpp): the planning window, how near the mapped
// obstacles a route may pass, and how far ahead the MPC's waypoint is taken.
#include "dodge/param/table.hpp"
#include "dodge/status.hpp"

namespace dodge {

// Cells per side of the planning window, at most (the map's cells; route_planner.hpp).
inline constexpr int kMaxRouteSide = 128;
// Stencil half-width in cells at most: proximity_m / cell_size stays within it.
inline constexpr int kMaxRouteStencilHalf = 16;
// Smallest planning window, in cells per side.
inline constexpr int kMinRouteSide = 8;
// Largest hysteresis: the previous route must not become free.
inline constexpr double kMaxRouteHysteresis = 0.9;

// Declared in route_params.def (name, default, unit, range, purpose; docs/parameters.md).
struct RouteParams {
#include "dodge/param/fields.inc"
#include "dodge/map/route_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, RouteParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/map/route_params.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range and proximity_m >= blocked_clearance_m; else
// InvalidInput.
Status validate(const RouteParams& params);

}  // namespace dodge
