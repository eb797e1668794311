#pragma once
// RoutePlanner: the MPC's waypoint toward the goal around what the static map holds. The MPC
// (core/dodge/plan) is local: its 1.5 s horizon and its pull toward the goal stop it in front of
// a partition that lies across the straight line, and a door off that line is never tried. A
// grid search over the map's cells gives the way round; the MPC flies toward a point of it.
//
//   RoutePlanner route(params);                             // ~0.4 MB: static storage or heap
//   route.plan(map, mav_p_w, goal, &waypoint);              // every MPC step
//
// One plan():
//  1. the window: window_side_cells map cells square, centred on the MAV's cell; the goal is
//     clamped into it when it lies outside (the route then heads for the window's edge);
//  2. costs: every reported map cell with an occupied slab within height_band_m of the flight's
//     altitude band stamps its neighbourhood: blocked within blocked_clearance_m (passable at
//     blocked_cost), and up to proximity_cost more within proximity_m. Unmapped space is free;
//     given the known-free space (free_space.hpp), a free cell not seen free lately costs
//     unknown_cost times more: a door the camera sees through is dearer to miss than a wall's
//     unmapped end is to try;
//  3. when the straight line from the MAV to the (clamped) goal crosses no blocked cell, the
//     waypoint is the goal itself and no search runs: open space flies as without a route;
//  4. otherwise A* from the MAV's cell to the goal's (8-connected, octile heuristic, ties by
//     cell index, the previous route's cells `hysteresis` cheaper), and the waypoint is the
//     farthest route cell within lookahead_m of path that the MAV sees in an unblocked line
//     (blocked cells of the route's corridor, its cells and their neighbours, count as free
//     there: a door narrower than twice blocked_clearance_m is all blocked, and a waypoint
//     held in front of it would stop the MPC there), at the goal's altitude.
// Blocked cells that the line starts or ends in (a MAV or goal near a wall) do not break it.
//
// Validation: InvalidInput, with *waypoint = goal and nothing else changed, for invalid
// parameters, a non-finite position or goal, or a map whose cells are larger than the stencil
// allows (proximity_m / cell_size_m > kMaxRouteStencilHalf). No call allocates; identical
// calls give bit-identical routes.
#include <cstdint>

#include "dodge/fixed_vector.hpp"
#include "dodge/map/free_space.hpp"
#include "dodge/map/route_params.hpp"
#include "dodge/map/static_map.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge {

inline constexpr int kMaxRouteCells = kMaxRouteSide * kMaxRouteSide;
// Route cells kept (for the waypoint, the hysteresis and logs): the path from the MAV on.
inline constexpr int kMaxRoutePath = 512;

struct RouteInfo {
  Status status = Status::NotReady;  // of the last plan()
  bool direct = false;        // the straight line to the goal was unblocked: waypoint = goal
  bool goal_clamped = false;  // the goal lay outside the window
  int expanded = 0;           // cells A* closed
  int path_cells = 0;         // cells of the route (0 when direct)
  double path_length_m = 0.0; // along the route, from the MAV's cell to the goal's
  int mapped_cells = 0;       // map cells that stamped costs
  int unknown_cells = 0;      // window cells neither mapped, blocked nor seen free (0: direct)
  Vec3 waypoint_w = Vec3::Zero();
};

class RoutePlanner {
 public:
  explicit RoutePlanner(const RouteParams& params = RouteParams{});

  // Ok, or InvalidInput when the parameters failed validate(); then every plan() is refused.
  Status init_status() const { return init_status_; }

  // The waypoint for the MPC toward goal_w from mav_p_w around the map's reported cells
  // (header comment), with never-seen cells dearer when known_free is given. Ok, or
  // InvalidInput (see the header).
  Status plan(const StaticMap& map, const Vec3& mav_p_w, const Vec3& goal_w, Vec3* waypoint_w,
              const FreeSpace* known_free = nullptr);

  // Forgets the previous route (its hysteresis).
  void reset();

  const RouteParams& params() const { return params_; }
  const RouteInfo& info() const { return info_; }
  // The last route's cell centres from the MAV's cell on, at the goal's altitude (empty when
  // direct).
  const FixedVector<Vec3, kMaxRoutePath>& path() const { return path_; }

 private:
  struct Window {
    std::int32_t ix0 = 0, iy0 = 0;  // map key of local cell (0, 0)
    int side = 0;
    double cell_m = 0.0;
  };
  Status set_window(const StaticMap& map, const Vec3& mav_p_w);
  int local_of(double x_w, double y_w) const;  // -1 outside the window
  Vec3 cell_centre(int local, double z_m) const;
  void stamp_costs(const StaticMap& map, double z_lo_m, double z_hi_m);
  // Marks the free cells not seen free lately (unknown_), for the search's step costs.
  void stamp_unknown(const FreeSpace& known_free);
  bool line_unblocked(const Vec3& from_w, const Vec3& to_w, bool in_corridor) const;
  double step_cost(int to, bool diagonal) const;
  double heuristic(int from, int to) const;
  void search(int start, int target);
  bool heap_less(int a, int b) const;
  void heap_push_or_decrease(int cell);
  int heap_pop();
  void heap_sift_up(int pos);
  void heap_sift_down(int pos);
  void keep_route(int target, const Vec3& mav_p_w, const Vec3& target_w,
                  double goal_z_m, Vec3* waypoint_w);

  RouteParams params_;
  Status init_status_ = Status::Ok;
  RouteInfo info_;
  Window window_;
  // Per window cell: kFree / kBlocked / kMapped, the extra step-cost factor, the previous
  // route's flag and the A* state (cost so far, priority, parent, open / closed).
  std::uint8_t occupancy_[kMaxRouteCells]{};
  double extra_cost_[kMaxRouteCells]{};
  std::uint8_t preferred_[kMaxRouteCells]{};
  std::uint8_t unknown_[kMaxRouteCells]{};  // free, not seen free lately
  double g_[kMaxRouteCells]{};
  double f_[kMaxRouteCells]{};
  std::int32_t parent_[kMaxRouteCells]{};
  std::uint8_t state_[kMaxRouteCells]{};
  // Binary min-heap of open cells by (f, index); heap_pos_ is a cell's place in it. After the
  // search heap_ is scratch for the route's cells.
  std::int32_t heap_[kMaxRouteCells]{};
  std::int32_t heap_pos_[kMaxRouteCells]{};
  int heap_size_ = 0;
  // The previous route as map keys, for the hysteresis.
  std::int32_t prev_ix_[kMaxRoutePath]{};
  std::int32_t prev_iy_[kMaxRoutePath]{};
  int prev_count_ = 0;
  FixedVector<Vec3, kMaxRoutePath> path_;
};

}  // namespace dodge
