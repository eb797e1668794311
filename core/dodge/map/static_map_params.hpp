#pragma once
// Parameters of the static map (static_map.hpp): its grid, when a cell counts, how long it is
// kept and when free space clears it.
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

struct StaticMapParams {
  // Off: the pipeline neither fills nor queries the map, and static tracks keep competing
  // for the MPC's obstacle slots as they did without one.
  bool enabled = true;
  // Edge of a square cell in W's x-y plane: a 1.2 m door keeps about 1 m free between its
  // mapped jambs. 128 cells of 0.1 m: a 12.8 m window.
  double cell_size_m = 0.1;
  // Slots per side (1..kMaxStaticMapSide). Cells 'side' apart share a slot; the one nearer the
  // MAV keeps it.
  int window_side_cells = kMaxStaticMapSide;
  // Frames a cell must be seen occupied in before it is reported: one frame's stray POI is
  // noise.
  int min_hits = 2;
  // Fraction of the frames with a cell in view (and not seen through) that must see it
  // occupied: the estimate's pose noise moves a wall's edge into the next cell in some frames
  // only, and those cells would narrow a door.
  double min_hit_fraction = 0.5;
  // A cell not seen occupied for this long is dropped (so one out of view is kept this long).
  double keep_time_s = 10.0;
  // A cell is seen through when the nearest return of its image column lies farther than the
  // cell's far side by more than this (depth noise and the U-map's bin width stay below it).
  double clear_margin_m = 0.3;
  // Pixels a U-map cell needs to be a column's return, and pixels with data a cell's own rows
  // of that column need to count as seen through.
  int min_return_pixels = 3;
  // boxes_near's radius around the MAV: the horizon's reach (about 2 m/s x 1.5 s) plus room
  // for the MAV and the margins.
  double query_radius_m = 4.0;
  // A static track enters the map once settled_static (track.hpp) for this long since birth;
  // until then it stays with the moving obstacles (the pipeline ranks it for the MPC).
  double track_min_static_age_s = 1.5;
  // Slab k spans [slab_floor_m + k h, slab_floor_m + (k + 1) h) in W's z, h = slab_height_m;
  // heights below the first or above the last fall in it. 16 x 0.2 m from the floor: 3.2 m.
  double slab_height_m = 0.2;
  double slab_floor_m = 0.0;
  // Pixels of a cell's column and depth bin a slab needs to count as occupied (depth noise
  // scatters single pixels over the heights).
  int min_slab_pixels = 3;
  // A structure point stands for this much around it (half the detector's 0.1 m depth bin):
  // the boxes handed to the MPC are the points' extent in a cell grown by it, not the whole
  // cell, so a door's jamb does not close a cell's width of the door.
  double point_extent_m = 0.05;
  // Adjacent POI bins of one column spanning at most this are one surface seen through the
  // depth noise (a vertical wall is at one depth in a column): one point at their weighted
  // depth. Deeper runs (a table top seen from above) keep a point per bin.
  double surface_run_m = 0.5;
  // A cell's occupied part is the mean of its frames' extents over the last this many frames
  // that saw it (a running mean until then): long enough to average the pose noise out, short
  // enough to follow the estimate's slow drift.
  int extent_memory_frames = 30;
};

// Cell size in [kMinStaticMapCellM, kMaxStaticMapCellM]; finite positive keep time and radius;
// finite non-negative margin; side in [1, kMaxStaticMapSide]; min_hits, min_return_pixels,
// extent_memory_frames >= 1.
Status validate(const StaticMapParams& params);

}  // namespace dodge
