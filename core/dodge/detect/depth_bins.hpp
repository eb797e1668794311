#pragma once
// The depth bins of the U-depth map: edges from near_m to far_m, width
// max(bin_size_m, bin_growth_per_m * d^2) (see DetectorParams), and a 64 Ki-entry lookup table
// from a uint16 depth in millimetres to its bin, so the per-pixel work is one load.
#include <cstdint>

#include "dodge/detect/detect_capacity.hpp"
#include "dodge/detect/detector_params.hpp"

namespace dodge {

class DepthBins {
 public:
  static constexpr std::uint8_t kOutside = 0xFF;  // a depth outside [near, far), or 0

  // Number of bins the parameters ask for (may exceed kMaxDepthBins; -1 when nonsense).
  static int count_for(double near_m, double far_m, double bin_size_m, double growth_per_m);

  // Builds the edges and the table. InvalidInput (and no change) when the parameters are
  // invalid or need more than kMaxDepthBins bins.
  Status configure(const DetectorParams& params);

  int count() const { return count_; }
  double lower_m(int bin) const { return edges_m_[bin]; }
  double upper_m(int bin) const { return edges_m_[bin + 1]; }
  double center_m(int bin) const { return 0.5 * (edges_m_[bin] + edges_m_[bin + 1]); }
  std::uint8_t bin_of_mm(std::uint16_t depth_mm) const { return lut_[depth_mm]; }
  const std::uint8_t* table() const { return lut_; }
  // The same table with count() in place of kOutside: the U-map's cell of a depth, its spare
  // cell for no bin, in one load (UDepthMap::build).
  const std::uint8_t* cell_table() const { return cell_lut_; }
  // The deepest depth in a bin, in millimetres (every in-range uint16 depth is <= it).
  int last_mm() const { return last_mm_; }

 private:
  int count_ = 0;
  int last_mm_ = 0;
  double edges_m_[kMaxDepthBins + 1]{};
  std::uint8_t lut_[65536]{};
  std::uint8_t cell_lut_[65536]{};
};

}  // namespace dodge
