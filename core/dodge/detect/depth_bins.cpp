#include "dodge/detect/depth_bins.hpp"

#include <algorithm>
#include <cmath>

namespace dodge {
namespace {

double bin_width(double lower_m, double bin_size_m, double growth_per_m) {
  return std::max(bin_size_m, growth_per_m * lower_m * lower_m);
}

}  // namespace

int DepthBins::count_for(double near_m, double far_m, double bin_size_m, double growth_per_m) {
  if (!(std::isfinite(near_m) && std::isfinite(far_m) && std::isfinite(bin_size_m) &&
        std::isfinite(growth_per_m)) ||
      near_m <= 0.0 || far_m <= near_m || bin_size_m <= 0.0 || growth_per_m < 0.0)
    return -1;
  int n = 0;
  // A last sliver narrower than a millimetre is not a bin of its own.
  for (double e = near_m; e < far_m - 1e-3; e += bin_width(e, bin_size_m, growth_per_m)) {
    if (++n > kMaxDepthBins) return n;
  }
  return n;
}

Status DepthBins::configure(const DetectorParams& params) {
  if (!ok(validate(params))) return Status::InvalidInput;
  const int n =
      count_for(params.near_m, params.far_m, params.bin_size_m, params.bin_growth_per_m);
  if (n < 1 || n > kMaxDepthBins) return Status::InvalidInput;
  count_ = n;
  double e = params.near_m;
  for (int i = 0; i < n; ++i) {
    edges_m_[i] = e;
    e += bin_width(e, params.bin_size_m, params.bin_growth_per_m);
  }
  edges_m_[n] = params.far_m;
  // Table: a depth of m millimetres lies in the bin whose [lower, upper) holds m / 1000.
  int bin = 0;
  for (int mm = 0; mm < 65536; ++mm) {
    const double d = mm * 1e-3;
    if (mm == 0 || d < edges_m_[0] || d >= edges_m_[n]) {
      lut_[mm] = kOutside;
      continue;
    }
    while (bin + 1 < n && d >= edges_m_[bin + 1]) ++bin;
    lut_[mm] = static_cast<std::uint8_t>(bin);
    last_mm_ = mm;
  }
  const auto no_bin = static_cast<std::uint8_t>(n);
  for (int mm = 0; mm < 65536; ++mm) cell_lut_[mm] = lut_[mm] == kOutside ? no_bin : lut_[mm];
  return Status::Ok;
}

}  // namespace dodge
