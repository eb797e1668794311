#pragma once
// FreeSpace: where the depth images showed free space at the camera's height lately, as a
// bounded 2-D grid in W (issue 25's known-free space). The static map (static_map.hpp) holds
// what was seen occupied; everything else is either seen free or never seen, and a route
// through never-seen space (round a wall's unmapped end, behind the MAV) is a guess the camera
// may refute only when the MAV is already there. The route planner (route_planner.hpp) makes
// never-seen cells dearer than seen-free ones.
//
//   FreeSpace free_space(params);                 // ~0.4 MB: static storage or the heap
//   free_space.update(frame, intrinsics, pose);   // every depth frame
//   free_space.seen_free(x_w, y_w);               // the route's cost of a cell
//
// One update(), at the pose's time t: every column_step_px-th image column is one free ray.
// Of its every row_step_px-th pixel with data, the point (eq. 3, through the pose into W; a
// depth beyond max_range_m is taken at max_range_m and proves only free space) either lies
// within band_half_height_m of the camera's height, where a real return blocks the ray at its
// horizontal distance and every point proves the band free to it, or outside the band, where
// its ray proves the band free as far as it stays inside it (the horizontal distance at which
// it leaves the band). The column's free length is the farthest proof, cut at the nearest
// block, less end_margin_m; the cells under the ray's horizontal direction (the column's
// principal-row ray) from the camera to that length are marked seen free at t, and so are the
// cells of the disc of own_radius_m round the camera (the MAV is there). A pixel
// without data proves and blocks nothing: what is too near or too dark for the camera is the
// FOV rows' and the MAV's own concern, and seen-free cells only lower a route's cost.
//
// The frontier (frontier_boxes_near): cells not known free with a known-free 4-neighbour, near
// the MAV. As static boxes (a column of the unknown, frontier_half_height_m above and below
// the MAV) they keep the MPC's plan, the MAV's ball and its chance term, in seen-free space:
// every way from there into the unknown crosses the frontier. Faces of boxes farther in would
// be behind the frontier's.
//
// Grid: square cells of cell_size_m keyed by (ix, iy) = floor(x / cell, y / cell), in slot
// (ix mod side, iy mod side), the slot remembering its key. A marked cell takes a slot held by
// another key when that key is no longer known free (older than keep_time_s) or lies farther
// from the camera; else the mark is dropped (info().num_rejected).
//
// Validation: InvalidInput with nothing changed for invalid params, frame, intrinsics or pose,
// a pose farther than kMaxFreeSpaceCoordinateM from the origin, or a time before the previous
// one. A repeated time is a duplicate frame: Ok, nothing changes. No call allocates; identical
// calls give bit-identical grids.
#include <cstdint>

#include "dodge/capacity.hpp"

#include "dodge/map/free_space_params.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge {

// Frontier boxes' ids are this plus their slot: apart from the static map's (its slots).
inline constexpr int kFrontierBoxIdBase = 1 << 20;
// Positions the grid accepts (|x|, |y| of the pose): keys floor(x / cell) stay inside int32.
inline constexpr double kMaxFreeSpaceCoordinateM = 1.0e5;
inline constexpr int kMaxFreeSpaceSlots = kMaxFreeSpaceSide * kMaxFreeSpaceSide;

struct FreeCell {
  bool valid = false;
  std::int32_t ix = 0, iy = 0;  // key: the cell spans [ix, ix + 1) x [iy, iy + 1) cells in W
  double seen_free_t_s = 0.0;   // latest frame that saw it free
};

struct FreeSpaceInfo {
  Status status = Status::NotReady;  // of the last update
  double t_s = 0.0;
  long frames = 0;          // updates accepted (duplicates not counted)
  int num_rays = 0;         // columns with a free length this frame
  int num_marked = 0;       // cell marks this frame
  int num_rejected = 0;     // marks dropped: their slot holds a nearer key still known free
};

class FreeSpace {
 public:
  explicit FreeSpace(const FreeSpaceParams& params = FreeSpaceParams{});

  // Ok, or InvalidInput when the parameters failed validate(); then every update is refused.
  Status init_status() const { return init_status_; }

  // One depth frame at pose.t_s (see the header comment). Ok or InvalidInput.
  Status update(const DepthImageView& frame, const CameraIntrinsics& intrinsics,
                const PoseEstimate& pose);

  // Whether the cell holding (x_w, y_w) was seen free within keep_time_s of the last update.
  // False before the first update and for non-finite or out-of-range positions.
  bool seen_free(double x_w, double y_w) const;

  // Appends to out the frontier cells (header comment) whose square lies within radius_m of
  // p_w horizontally, nearest first (ties by key: ix, then iy), at most max_boxes, each its square from
  // p_w.z() - half_height_m to p_w.z() + half_height_m, id kFrontierBoxIdBase + slot.
  // CapacityExceeded when more qualify than fit (max_boxes or out's room: the nearest kept);
  // InvalidInput (out untouched) for a non-finite p_w, radius_m or half_height_m <= 0, or a
  // radius wider than the grid's window.
  Status frontier_boxes_near(const Vec3& p_w, double radius_m, double half_height_m,
                             int max_boxes, StaticBoxList* out) const;

  // Forgets every cell and the time; keeps the parameters.
  void reset();

  const FreeSpaceParams& params() const { return params_; }
  const FreeSpaceInfo& info() const { return info_; }
  int slot_count() const { return side_ * side_; }
  const FreeCell& slot(int i) const { return cells_[i]; }

 private:
  // Column u's horizontal free length from the camera (0: nothing proved); column_w: its
  // part of a pixel's ray in W (row_w_ holds the rows' parts).
  double column_free_length(const DepthImageView& frame, int u, const Vec3& column_w) const;
  void mark_ray(const Vec3& camera_w, double dx, double dy, double length_m);
  void mark(std::int32_t ix, std::int32_t iy, const Vec3& camera_w);
  void mark_disc(const Vec3& centre_w, double radius_m);
  bool known_free(std::int32_t ix, std::int32_t iy) const;
  int slot_index(std::int32_t ix, std::int32_t iy) const;

  FreeSpaceParams params_;
  Status init_status_ = Status::Ok;
  int side_ = kMaxFreeSpaceSide;
  FreeSpaceInfo info_;
  bool has_time_ = false;
  double t_s_ = 0.0;
  FreeCell cells_[kMaxFreeSpaceSlots];
  Vec3 row_w_[kMaxImageHeight];  // per image row, its part of a pixel's ray in W (this frame)
};

}  // namespace dodge
