#pragma once
// Parameters of the route planner (route_planner.hpp): the planning window, how near the mapped
// obstacles a route may pass, and how far ahead the MPC's waypoint is taken.
#include "dodge/status.hpp"

namespace dodge {

// Cells per side of the planning window, at most (the map's cells; route_planner.hpp).
inline constexpr int kMaxRouteSide = 128;
// Stencil half-width in cells at most: proximity_m / cell_size stays within it.
inline constexpr int kMaxRouteStencilHalf = 16;

struct RouteParams {
  // Off: the MPC is given the goal itself, and walls it cannot see past hold it in a local
  // minimum (the goal straight behind a partition).
  bool enabled = true;
  // The window centred on the MAV's cell, in map cells: 128 x 0.1 m = 12.8 m.
  int window_side_cells = kMaxRouteSide;
  // A cell whose square comes within this of a mapped cell's square is blocked: about the MAV
  // radius plus a margin. Blocked cells stay passable at blocked_cost, so a MAV (or goal) that
  // is already that close still gets a route out.
  double blocked_clearance_m = 0.42;
  double blocked_cost = 50.0;  // step-cost factor in a blocked cell (>= 1)
  // Within this of a mapped cell a step costs up to proximity_cost more (linear to 0 at the
  // edge): routes keep to the middle of a door or a corridor.
  double proximity_m = 1.0;
  double proximity_cost = 2.0;
  // Mapped cells count when their z range comes within this of the flight's altitude band
  // (between the MAV's and the goal's altitude): a table top well below the flight is no wall.
  double height_band_m = 0.6;
  // The MPC's waypoint: the farthest route cell within this path length that the MAV sees in a
  // straight, unblocked line; the goal itself when the straight line to it is unblocked.
  double lookahead_m = 4.0;
  // The previous route's cells cost this fraction less: a route round a symmetric obstacle does
  // not flip sides from one step to the next.
  double hysteresis = 0.2;
};

// window_side_cells in [8, kMaxRouteSide]; positive finite clearance, proximity and lookahead;
// proximity_m >= blocked_clearance_m; blocked_cost >= 1; proximity_cost >= 0; hysteresis in
// [0, 0.9]; height_band_m >= 0.
Status validate(const RouteParams& params);

}  // namespace dodge
