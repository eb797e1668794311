#include "dodge/detect/detector_params.hpp"

#include "dodge/detect/depth_bins.hpp"
#include "dodge/param/range_check.hpp"

namespace dodge {

Status validate(const DetectorParams& p) {
  if (!param::in_declared_ranges(p)) return Status::InvalidInput;
  if (!(p.far_m > p.near_m)) return Status::InvalidInput;
  const int bins = DepthBins::count_for(p.near_m, p.far_m, p.bin_size_m, p.bin_growth_per_m);
  if (bins < 1 || bins > kMaxDepthBins) return Status::InvalidInput;
  const bool power_of_two = (p.column_group & (p.column_group - 1)) == 0;
  if (!power_of_two) return Status::InvalidInput;
  if (!(p.front_quantile < p.back_quantile)) return Status::InvalidInput;
  return Status::Ok;
}

}  // namespace dodge
