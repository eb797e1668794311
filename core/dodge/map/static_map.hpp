#pragma once
// StaticMap: what the depth images showed of walls, partitions, furniture and static tracks,
// kept as a bounded 2-D grid in W (issue 18). The detector flags such things as structure and
// the tracker does not follow them; the map keeps their footprint cell by cell (a box around
// an oblique wall's detection would span the whole corridor) and hands the cells near the MAV
// to the MPC as StaticBoxes (static_obstacle.hpp).
//
//   StaticMap map(params);                                  // ~0.9 MB: static storage or heap
//   map.update(frame, intrinsics, detector.u_map(), detector.depth_bins(),
//              detections, tracker.tracks(), pose);         // every depth frame
//   map.boxes_near(mav_p_w, params.query_radius_m, &boxes); // every MPC step
//
// Grid: square cells of cell_size_m keyed by integer coordinates (ix, iy) = floor(x / cell,
// y / cell); a cell lives in slot (ix mod side, iy mod side) of a side x side array and the
// slot remembers its key, so two cells `side` apart are told apart. When an observation maps
// to a slot held by another cell, the one nearer the MAV (horizontally, by cell centre) keeps
// the slot: a farther resident is evicted (the window follows the MAV), a farther newcomer is
// rejected and update() reports CapacityExceeded.
//
// One update(), at the pose's time t:
//  1. forget: cells not seen occupied for keep_time_s are dropped;
//  2. clear: a cell whose occupied part's middle projects into a U-map column whose rows at
//     the cell's occupied slabs' heights hold min_return_pixels pixels with data more than
//     clear_margin_m beyond the cell's far side (beyond the detector's range too: they prove
//     the ray free) and fewer obstacle pixels at or before it, was seen through and is
//     dropped, when those rows are all inside the image or at least half its slabs pass the
//     test below (a lintel seen from close by, the door's rows under it in view, is not).
//     Else it is looked through slab
//     by slab: an occupied height slab whose own rows pass that test is dropped (a lintel's
//     slabs stay, the door's below it go), and a cell left without slabs is dropped. Out of
//     view, nearer than the bins, or without data in its rows: kept. A slab whose rows in the
//     columns through the two corners of the occupied part at its extreme bearings hold
//     min_return_pixels obstacle pixels at or before it is kept too: the pose's error now
//     against the one the cell was mapped with moves a jamb's edge cell's middle into the
//     door's columns, its whole width rarely;
//  3. insert: every surface cell (surface_bins.hpp: runs of candidate cells with a POI or
//     T_POI's pixels together) of the U-map inside the column and depth range of a structure
//     detection (its column's centre at its bin's centre depth, through the pose into W; a run
//     of adjacent surface bins no deeper than surface_run_m is one point at its count-weighted
//     depth: a surface seen through the depth noise; each point stands for point_extent_m
//     along its ray, the depth's uncertainty, and not across it), its
//     height slabs those with min_slab_pixels of that column's pixels in that bin (the
//     detection's box when none has), and all slabs above (below) them when min_slab_pixels of
//     those pixels lie in the image's top (bottom) rows: the surface goes on out of view (a
//     detection marked on_mapped_structure the same way, into cells it finds occupied only);
//     every Confirmed (matched this frame) Static track's footprint (its yawed box)
//     rasterised by cell centre, z from its box. A cell seen again widens its z range
//     (min / max), counts one hit per frame, takes the frame time and the pose's horizontal
//     variance into a running mean (its boxes' sigma_m: where it is in W is that uncertain).
// Cells with min_hits hits, and hits in min_hit_fraction of the frames that had them in view,
// are reported (boxes_near, num_reported): one frame's stray POI, or a cell the pose noise
// spills a jamb's edge into now and then, is noise.
// Each cell keeps a mask of occupied height slabs: boxes_near gives one box per run of them.
//
// Validation: InvalidInput with nothing changed for invalid params, frame, intrinsics or pose,
// a pose farther than kMaxStaticMapCoordinateM from the origin, a U-map or bins that do not
// belong to the frame, non-finite detections or tracks, or a time before the previous one. A
// repeated time is a duplicate frame: Ok, nothing changes. No call allocates; identical calls
// give bit-identical maps.
#include <cstdint>

#include "dodge/detect/depth_bins.hpp"
#include "dodge/detect/detection.hpp"
#include "dodge/detect/u_depth_map.hpp"
#include "dodge/map/static_map_params.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/status.hpp"
#include "dodge/track/track.hpp"
#include "dodge/types.hpp"

namespace dodge {

inline constexpr int kMaxStaticMapSlots = kMaxStaticMapSide * kMaxStaticMapSide;
// Positions the map accepts (|x|, |y| of the pose): keys floor(x / cell) stay inside int32.
inline constexpr double kMaxStaticMapCoordinateM = 1.0e5;
// Cells per side structure_near looks at, at most.
inline constexpr int kMaxStructureScanCells = 64;

struct StaticCell {
  bool occupied = false;
  std::int32_t ix = 0, iy = 0;  // key: the cell spans [ix, ix + 1) x [iy, iy + 1) cells in W
  double z_min_m = 0.0, z_max_m = 0.0;  // extent of what was seen (merged min / max)
  std::uint16_t slabs = 0;      // occupied height slabs (StaticMapParams::slab_height_m)
  // What of the square is occupied, in W: the running mean over the frames that saw it of each
  // frame's extent (its structure points' min / max, the whole square for a track's footprint).
  // A mean, not the union: the pose noise scatters a jamb's edge by a few cm from frame to
  // frame, and the union of hundreds of frames would carry the noise's extreme (about 3 sigma).
  double x_lo_m = 0.0, x_hi_m = 0.0, y_lo_m = 0.0, y_hi_m = 0.0;
  // The latest hit frame's own extent and its weight in the means.
  double frame_x_lo_m = 0.0, frame_x_hi_m = 0.0, frame_y_lo_m = 0.0, frame_y_hi_m = 0.0;
  double frame_weight = 1.0;
  // The pose's horizontal variance (mean of Sigma_xx, Sigma_yy) over the frames that saw it,
  // a running mean as the extent's: what its position in W is uncertain by (box_of's sigma_m).
  double pose_var_m2 = 0.0;
  double last_seen_t_s = 0.0;   // latest frame that saw it occupied
  long last_hit_frame = -1;     // the map's frame counter at that frame (one hit per frame)
  int hits = 0;                 // frames that saw it occupied
  int views = 0;                // later frames that had it in view (and did not see through it)
  bool from_structure = false;  // a structure point fell in it (not only a track's footprint)
};

struct StaticMapInfo {
  Status status = Status::NotReady;  // of the last update
  double t_s = 0.0;
  long frames = 0;                   // updates accepted (duplicates not counted)
  bool repeated_timestamp = false;
  int num_cells = 0;                 // occupied slots, reported or not
  int num_reported = 0;              // of which with min_hits hits
  int num_structure_points = 0;      // surface points inserted from structures this frame
  int num_track_cells = 0;           // footprint cells inserted from static tracks this frame
  int num_new = 0;                   // cells created this frame
  int num_forgotten = 0;             // dropped after keep_time_s this frame
  int num_cleared = 0;               // seen through this frame
  int num_evicted = 0;               // farther cells that gave their slot to a nearer one
  int num_rejected = 0;              // observations dropped: their slot holds a nearer cell
};

class StaticMap {
 public:
  explicit StaticMap(const StaticMapParams& params = StaticMapParams{});

  // Ok, or InvalidInput when the parameters failed validate(); then every update is refused.
  Status init_status() const { return init_status_; }

  // One depth frame at pose.t_s (see the header comment): `frame` gives the image size, u_map
  // and bins are the detector's for this frame, detections its output, tracks the tracker's
  // after this frame. Ok, CapacityExceeded (observations rejected at occupied slots, the rest
  // processed) or InvalidInput (nothing changed).
  Status update(const DepthImageView& frame, const CameraIntrinsics& intrinsics,
                const UDepthMap& u_map, const DepthBins& bins, const DetectionList& detections,
                const TrackList& tracks, const PoseEstimate& pose);

  // The reported cells whose square lies within radius_m of p_w (horizontal distance to the
  // square), nearest first (ties by key), each as its square x [z_min, z_max] with id = its
  // slot. CapacityExceeded when more than kMaxStaticBoxes qualify (the nearest kept);
  // InvalidInput (out untouched) for a non-finite p_w or radius_m <= 0.
  Status boxes_near(const Vec3& p_w, double radius_m, StaticBoxList* out) const;

  // The reported cells that a structure point fell in with their centre outside the square of
  // half side inner_half_m around p_w and inside the one of outer_half_m (horizontally): many
  // beside a static track make it a piece of a wall the detector saw narrow (its end, cut by
  // the image's edge), the wall going on beside it; a pillar tall enough to be a structure has
  // its structure cells in its own footprint, a few beyond it. 0 for a non-finite p_w or sizes
  // not 0 <= inner <= outer. At most kMaxStructureScanCells cells per side are looked at.
  int structure_cells_around(const Vec3& p_w, double inner_half_m, double outer_half_m) const;

  // Of the detection's surface cells of the U-map (its columns and depth range; each a point at
  // its column's centre, its bin's centre depth and the detection's height in B, through the
  // pose), the fraction that fall in or beside (one cell) a reported structure cell with an
  // occupied slab within the detection's heights: near 1 for a piece of a mapped wall that the
  // image's edges cut to a person's size, near 0 for a person in front of it (0.2 m or more
  // from its surface). 0 without surface cells or for a non-finite pose.
  double mapped_structure_fraction(const Detection& detection, const CameraIntrinsics& intrinsics,
                                   const UDepthMap& u_map, const DepthBins& bins,
                                   const PoseEstimate& pose) const;

  // Forgets every cell and the time; keeps the parameters.
  void reset();

  const StaticMapParams& params() const { return params_; }
  const StaticMapInfo& info() const { return info_; }
  int side() const { return side_; }
  int slot_count() const { return side_ * side_; }
  const StaticCell& slot(int i) const { return cells_[i]; }
  bool reported(const StaticCell& cell) const {
    return cell.occupied && cell.hits >= params_.min_hits &&
           cell.hits >= params_.min_hit_fraction * (cell.views + 1);
  }
  // The slot of key (ix, iy), and the cell's occupied part of its square (x_lo_m .. y_hi_m) in
  // W over its whole z extent.
  int slot_of(std::int32_t ix, std::int32_t iy) const;
  StaticBox box_of(const StaticCell& cell, int slot) const;
  // The cell's square over each run of occupied slabs (within its z extent), up to max_boxes
  // into out; returns how many.
  int slab_boxes_of(const StaticCell& cell, int slot, StaticBox* out, int max_boxes) const;
  // The slabs that heights [z_lo_m, z_hi_m) touch (z_lo_m alone when they are equal).
  std::uint16_t slab_mask(double z_lo_m, double z_hi_m) const;

 private:
  Status validate_frame(const DepthImageView& frame, const CameraIntrinsics& intrinsics,
                        const UDepthMap& u_map, const DepthBins& bins,
                        const DetectionList& detections, const TrackList& tracks,
                        const PoseEstimate& pose) const;
  // The cell's occupied slabs that this frame sees through (see the header comment): through
  // the middle of its occupied part, and at neither corner of it at the extreme bearings
  // anything at or before it.
  std::uint16_t slabs_seen_through(const StaticCell& cell, const DepthImageView& frame,
                                   const CameraIntrinsics& intrinsics, const UDepthMap& u_map,
                                   const DepthBins& bins, const PoseEstimate& pose,
                                   const Mat3& r_bw) const;
  // The same in the one U-map column through (x_w, y_w) and the cell's rows there, the free
  // evidence beyond far_side_m along the optical axis; *blocked: the slabs whose rows show
  // min_return_pixels obstacle pixels at or before it.
  std::uint16_t slabs_seen_through_at(const StaticCell& cell, double x_w, double y_w,
                                      double far_side_m, const DepthImageView& frame,
                                      const CameraIntrinsics& intrinsics, const UDepthMap& u_map,
                                      const PoseEstimate& pose, const Mat3& r_bw,
                                      std::uint16_t* blocked) const;
  // The cell's centre, at its mid height, inside the image and the detector's range.
  bool in_view(const StaticCell& cell, const DepthImageView& frame,
               const CameraIntrinsics& intrinsics, const DepthBins& bins,
               const PoseEstimate& pose, const Mat3& r_bw) const;
  // Forgets and clears; the pose's body-from-world rotation (seen_through's and in_view's
  // r_bw) is computed once for all cells.
  void forget_and_clear(const DepthImageView& frame, const CameraIntrinsics& intrinsics,
                        const UDepthMap& u_map, const DepthBins& bins, const PoseEstimate& pose);
  void insert_structures(const CameraIntrinsics& intrinsics, int image_height, const UDepthMap& u_map,
                         const DepthBins& bins, const DetectionList& detections,
                         const PoseEstimate& pose);
  void insert_static_tracks(const TrackList& tracks, const PoseEstimate& pose);
  // One structure point at depth_m in the column centred on u_centre; slab_pixels: its
  // pixels per height slab; past_top / past_bottom: its surface leaves the image there.
  void insert_structure_point(const CameraIntrinsics& intrinsics, const PoseEstimate& pose,
                              const Mat3& r_wb, double u_centre, double depth_m, double z_b,
                              double z_lo, double z_hi, const int* slab_pixels, bool past_top,
                              bool past_bottom, bool refresh_only);
  // For U-map column col: per depth bin of wanted[0 .. n_wanted), the pixels in each height
  // slab (at the bin's depth, through the pose), their number and the sum of their heights in
  // B (from their rows' sum).
  void column_bin_slabs(const UDepthMap& u_map, const DepthBins& bins,
                        const CameraIntrinsics& intrinsics, const PoseEstimate& pose, int col,
                        int image_height, const int* wanted, int n_wanted);
  // One observation of the cell holding point (x, y): [x -+ half_x] x [y -+ half_y] with
  // heights [z_lo, z_hi], seen from `pose`. whole_square: it covers the cell's square (a
  // footprint) instead.
  void observe(double x_w, double y_w, double half_x_m, double half_y_m, double z_lo_m,
               double z_hi_m, std::uint16_t slabs, bool whole_square, const PoseEstimate& pose);
  // floor((z - slab_floor_m) / slab_height_m) within the slabs; inline, as the pixel passes
  // call it at every run of rows: for x = (z - floor) / h, floor(x) > 0 exactly when x >= 1,
  // and then it is x truncated.
  int slab_of(double z_m) const {
    const double x = (z_m - params_.slab_floor_m) / params_.slab_height_m;
    if (!(x >= 1.0)) return 0;
    return x >= kStaticMapSlabs - 1 ? kStaticMapSlabs - 1 : static_cast<int>(x);
  }
  double centre_distance_m(std::int32_t ix, std::int32_t iy, const Vec3& p_w) const;

  StaticMapParams params_;
  Status init_status_ = Status::Ok;
  int side_ = kMaxStaticMapSide;
  StaticMapInfo info_;
  bool has_time_ = false;
  double t_s_ = 0.0;
  long frame_ = 0;
  StaticCell cells_[kMaxStaticMapSlots]{};
  // column_bin_slabs': per depth bin of one column, its pixels per height slab, its pixels
  // (bin_z_b_sum_m_ below: the sum of their heights in B).
  std::uint16_t bin_slab_pixels_[kMaxDepthBins][kStaticMapSlabs]{};
  int bin_pixels_[kMaxDepthBins]{};
  int bin_top_pixels_[kMaxDepthBins]{};     // of them in the image's top rows
  int bin_bottom_pixels_[kMaxDepthBins]{};  // and in its bottom rows
  // column_bin_slabs' scratch. Per bin (indexed by a pixel's bin byte): whether it is counted;
  // its depth and the constant part of its pixels' z_W; its current run of rows in one slab
  // (the run's slab, last row and pixels so far; kNoRun for a bin not counted); and the sum of
  // its pixels' rows (z_B is linear in the row: their z_B sum follows from it and their count).
  static constexpr int kNoRun = 0x7fffffff;
  std::uint8_t bin_wanted_[256]{};
  double bin_depth_m_[256]{};
  double bin_z_w_base_m_[kMaxDepthBins]{};
  int bin_run_slab_[kMaxDepthBins]{};
  int bin_run_end_[256]{};
  std::uint32_t bin_run_pixels_[256]{};  // unsigned: uncounted bins wrap harmlessly
  std::uint32_t bin_row_sum_[256]{};  // unsigned: uncounted bins wrap harmlessly
  double bin_z_b_sum_m_[kMaxDepthBins]{};
};

}  // namespace dodge
