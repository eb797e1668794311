#pragma once
// Parameters of the U-depth obstacle detector (paper §III-A), with the defaults that the tests
// of tests/detect were tuned on (D435 at 848x480 or 640x480, people at 1-5 m). The host reads
// them from YAML; every field is validated by validate(DetectorParams).
#include "dodge/status.hpp"

namespace dodge {

struct DetectorParams {
  // --- U-depth map (eq. 1's histogram) ---------------------------------------------------
  // Depth range of the histogram: the D435's useful range. Pixels outside it are ignored.
  double near_m = 0.3;
  double far_m = 5.0;  // at most kMaxFarLimitM
  // Bin width at depth d: max(bin_size_m, bin_growth_per_m * d^2). Uniform 0.1 m bins by
  // default (tests: "binning choice", noisy people 1-5 m and empty rooms): 0.1 m finds all,
  // 0.05 m misses far people (their noisy pixels split below T_POI), and bins widening like
  // the stereo error (growth 0.01: 0.25 m at 5 m) find all too but give thicker boxes and
  // collect f H growth floor and ceiling pixels per column at every depth, which without
  // ground removal passed the candidate threshold beyond ~4 m and merged far people into a
  // floor "structure".
  double bin_size_m = 0.1;
  double bin_growth_per_m = 0.0;
  // Image columns summed into one U-map column (1, 2, 4 or 8). 2 halves the labelling work at
  // 848 px and still resolves 2.5 cm at 5 m.
  int column_group = 2;

  // --- Points of interest (eq. 1: T_POI = f T_ho / d_bin) --------------------------------
  // T_ho: the height of surface a column must show within one bin to be an obstacle there
  // (erratum 6). 0.4 m: a person (>= 1 m tall in view even at close range) clears it with
  // margin, the floor and ceiling (f H dd / d^2 pixels per bin) never do, and noise-split far
  // bins still do (tests: "T_ho choice" sweeps 0.2-0.8 m).
  double obstacle_height_threshold_m = 0.4;
  // A surface within reach of the camera cannot fill more than the image: the threshold is
  // capped at this fraction of the column height, so near obstacles stay detectable.
  double poi_max_column_fraction = 0.3;
  // "Grouped with other candidate points in their neighborhood" (§III-A-1): hysteresis. Cells
  // above candidate_fraction x T_POI join a region when connected to a POI; a region needs
  // at least one POI. This keeps an obstacle whose depths straddle bins (a curved body near
  // the camera, stereo noise far away) in one piece with all of its pixels.
  double candidate_fraction = 0.3;
  // Cells whose bins are up to this many empty bins apart in neighbouring columns still
  // connect (0: 8-connectivity only).
  int bin_gap = 0;

  // --- Ground removal (ground_filter.hpp) ---------------------------------------------------
  // Pixels whose world height is below ground_z_w + ground_clearance_m are ignored. The world
  // frame of the VIO has the take-off floor at z = 0; obstacles lower than the clearance do
  // not threaten a flying MAV. Off: the floor's pixels bias the boxes (see the header).
  bool ground_removal = true;
  double ground_z_w = 0.0;
  double ground_clearance_m = 0.15;

  // --- Region filter ----------------------------------------------------------------------
  double min_width_m = 0.10;    // narrower regions are noise (a post 10 cm wide still passes)
  int min_pixels = 100;         // pixels in the region's POI cells

  // --- Range extent (eq. 2; obstacle_box.hpp) ---------------------------------------------
  // rho_t (front) is this quantile of the horizontal ranges of the region's pixels (1 cm
  // resolution), robust to stray and noisy pixels.
  double front_quantile = 0.02;
  // rho_b (the silhouette) is this quantile. The silhouette of a curved body holds few pixels
  // (its depth changes fastest there): 0.99 keeps the person's thickness within -18..+26 %
  // over the test grid, 0.98 gives -23..+13 % but shortens the range more (tests' table).
  double back_quantile = 0.99;

  // --- Vertical extent (eq. 3) ------------------------------------------------------------
  // A row belongs to the obstacle when at least max(min_row_pixels, row_fill_fraction x box
  // width) of its pixels in [u_l, u_r] have depth in [d_t, d_t + l].
  double row_fill_fraction = 0.15;
  int min_row_pixels = 2;
  // The obstacle is the block of such rows with the most pixels, bridging gaps of up to this
  // many rows (dropouts); rows beyond a wider gap are another object in the same depth window.
  int row_gap_px = 6;

  // --- Flags --------------------------------------------------------------------------------
  int border_margin_px = 1;            // a box within this of the image edge touches it
  double structure_min_width_m = 1.5;  // wider, taller or thicker: structure (a wall)
  double structure_min_height_m = 2.5;
  double structure_min_thickness_m = 2.0;

  // --- Uncertainty (Sigma_o^B, Sigma_o,s^B; see detection_uncertainty.hpp) -------------------
  double stereo_baseline_m = 0.05;      // B of the D435
  double stereo_subpixel = 0.08;        // disparity error, pixels
  double depth_sigma_gain = 1.0;        // sigma_x = hypot(depth_sigma_floor_m, gain sigma_z(d))
  double depth_sigma_floor_m = 0.05;
  double pixel_sigma_px = 2.0;          // of the box centre in the image
  double lateral_sigma_floor_m = 0.03;
  double size_sigma_floor_m = 0.05;
  double size_sigma_gain = 2.0;         // thickness: gain * sigma_z(d); width, height: pixels
  double size_pixel_sigma_px = 3.0;
  // A box cut by the top or bottom image border is centred on its visible rows, not on the
  // obstacle (a person near the camera shows no feet: its centre reads ~0.35 m high): this
  // sigma is added to its vertical position, so the tracker leans on its motion model there
  // instead of following the cut with a z velocity. Metres.
  // docs/tuning.md "2026-12-14: cut position sigma 0.5 m"
  double cut_position_sigma_m = 0.5;
};

// Ok when every field is finite and in range (near < far <= 10 m, bins positive and at most
// kMaxDepthBins of them, quantiles ordered in (0, 1), ...), else InvalidInput.
Status validate(const DetectorParams& params);

}  // namespace dodge
