#pragma once
// UDepthDetector: obstacles from one depth image (paper §III-A, eqs. 1-4).
//
//   UDepthDetector detector(params);            // ~2.5 MB: static storage or the heap
//   DetectionList detections;
//   Status s = detector.detect(image, intrinsics, pose, detections);
//
// Per frame: (1) the U-depth map, a depth histogram per group of image columns; (2) its points
// of interest, cells above T_POI = f T_ho / d_bin (eq. 1); (3) POI regions by run-based
// connected-component labelling; (4) per region, the depths of its pixels give d_t and d_b
// (robust quantiles of their horizontal ranges), eq. 2 (perspective-corrected, see
// obstacle_box.hpp) the depth, lateral position, thickness and width, and eq. 3 the rows, hence height and vertical position;
// (5) the uncertainty model (detection_uncertainty.hpp) and eq. 4 with erratum 1 put each box
// in the world frame. Structures (wider, taller or thicker than a person-scale obstacle) are
// reported with their flag set; the tracker does not track them.
//
// Output: detections nearest first (by body-frame depth). detect() allocates nothing, reads
// no clock and gives bit-identical output for identical input.
#include "dodge/detect/depth_bins.hpp"
#include "dodge/detect/detection.hpp"
#include "dodge/detect/detector_params.hpp"
#include "dodge/detect/poi_grouping.hpp"
#include "dodge/detect/u_depth_map.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct DetectorInfo {
  Status status = Status::Ok;   // of the last detect()
  int pixels_in_range = 0;      // pixels with depth in [near_m, far_m)
  int poi_cells = 0;
  int poi_runs = 0;
  int regions = 0;              // connected POI regions
  int regions_too_small = 0;    // below min_width_m or min_pixels
  int regions_without_rows = 0; // no row passed eq. 3's grouping
  int regions_dropped = 0;      // beyond kMaxRegionCandidates or kMaxDetections (farthest)
  int detections = 0;
  int structures = 0;           // of which flagged structure
};

class UDepthDetector {
 public:
  explicit UDepthDetector(const DetectorParams& params = DetectorParams{});

  // Ok when the parameters given to the constructor are valid; otherwise every detect() call
  // returns InvalidInput.
  Status configuration_status() const { return configuration_; }

  // InvalidInput, with `out`, info() and the U-map unchanged, when the parameters, the image
  // (null data, size beyond 848 x 480, stride < width), the intrinsics (non-positive or
  // non-finite focal length) or the pose (non-finite, non-unit quaternion, non-SPD covariance)
  // are invalid. Otherwise `out` holds the detections and the status is Ok, or
  // CapacityExceeded when more than kMaxDetections obstacles were found (the nearest kept).
  Status detect(const DepthImageView& image, const CameraIntrinsics& intrinsics,
                const PoseEstimate& pose, DetectionList& out);

  const DetectorInfo& info() const { return info_; }
  const DetectorParams& params() const { return params_; }
  // Read-out for visualisation: the last frame's U-map with its POI mask, the bins and the
  // POI regions (PoiGrouping::region, in U-map coordinates).
  const UDepthMap& u_map() const { return map_; }
  const DepthBins& depth_bins() const { return bins_; }
  const PoiGrouping& poi_regions() const { return grouping_; }

 private:
  struct Candidate {
    int region = 0;
    int bin_top = 0;
  };
  void select_candidates(double fx);
  void label_candidate_cells();
  long region_range_histogram(const DepthImageView& image, int candidate, int u_left,
                              int u_right, int v_top, int v_bottom, int row_step);
  bool measure(const DepthImageView& image, const CameraIntrinsics& intrinsics,
               const PoseEstimate& pose, int candidate, Detection& d);

  DetectorParams params_;
  Status configuration_ = Status::InvalidInput;
  DetectorInfo info_;
  DepthBins bins_;
  GroundFilter ground_;
  UDepthMap map_;
  PoiGrouping grouping_;
  FixedVector<Candidate, kMaxRegionCandidates> candidates_;
  // Candidate index of a POI cell, or -1; U-map layout (UDepthMap::column_cells()).
  std::int8_t cell_candidate_[kMaxUMapColumns * (kMaxDepthBins + 1)]{};
  std::uint32_t fine_histogram_[kMaxFineBins]{};
  int fine_bins_ = 0;
  int fine_first_mm_ = 0;
  int row_counts_[kMaxImageHeight]{};
  std::uint16_t window_mm_[2 * kMaxImageWidth]{};
  double column_scales_[kMaxImageWidth]{};
  std::uint32_t column_scales_q14_[kMaxImageWidth]{};  // the same in 1/16384
};

}  // namespace dodge
