#include "dodge/detect/obstacle_box.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/detect/detect_capacity.hpp"

namespace dodge {
namespace {

double quantile_mm(const std::uint32_t* histogram, int bins, int first_mm, long total, double q) {
  const double target = q * static_cast<double>(total);
  double below = 0.0;
  for (int i = 0; i < bins; ++i) {
    const double n = histogram[i];
    if (n > 0.0 && below + n >= target) {
      const double fraction = (target - below) / n;
      return first_mm + (i + fraction) * kFineBinMm;
    }
    below += n;
  }
  return first_mm + static_cast<double>(bins) * kFineBinMm;
}

}  // namespace

RangeExtent range_extent_from_histogram(const std::uint32_t* histogram, int bins, int first_mm,
                                        long total, double front_quantile,
                                        double back_quantile) {
  RangeExtent e;
  e.front_m = 1e-3 * quantile_mm(histogram, bins, first_mm, total, front_quantile);
  e.back_m = 1e-3 * quantile_mm(histogram, bins, first_mm, total, back_quantile);
  return e;
}

void column_range_scales(const CameraIntrinsics& k, int width, double* scales) {
  for (int u = 0; u < width; ++u) {
    const double t = (u - k.cx) / k.fx;
    scales[u] = std::sqrt(1.0 + t * t);
  }
}

HorizontalBox horizontal_box(const RangeExtent& extent, int u_left, int u_right,
                             const CameraIntrinsics& k) {
  const double rho_t = extent.front_m;
  const double span = std::max(0.0, extent.back_m - rho_t);
  const double half = std::min(span + span * span / (2.0 * rho_t), 2.0 * span);  // A (header)
  // Bearings of the outer pixel edges (left positive).
  const double left = std::atan(-(u_left - 0.5 - k.cx) / k.fx);
  const double right = std::atan(-(u_right + 0.5 - k.cx) / k.fx);
  HorizontalBox box;
  box.range_m = rho_t + half;
  box.bearing_rad = 0.5 * (left + right);
  box.x_m = box.range_m * std::cos(box.bearing_rad);
  box.y_m = box.range_m * std::sin(box.bearing_rad);
  box.thickness_m = 2.0 * half;
  box.width_m = 2.0 * box.range_m * std::sin(0.5 * (left - right));
  return box;
}

VerticalExtent vertical_extent(const DepthImageView& image, const UDepthMap& map, int u_left,
                               int u_right, double range_lo_m, double range_hi_m,
                               const double* scales, const DetectorParams& params,
                               std::uint16_t* window_mm, int* row_counts) {
  // The range window as a depth window per column, so the pixel loop compares integers; lower
  // and upper bounds in separate uint16 arrays, so the loop vectorises 8 pixels a vector. A
  // lower bound clamped to 65535 still excludes every pixel: 65535 mm is in no bin.
  std::uint16_t* lo = window_mm;
  std::uint16_t* hi = window_mm + image.width;
  for (int u = u_left; u <= u_right; ++u) {
    lo[u] = static_cast<std::uint16_t>(std::min(
        65535, std::max(1, static_cast<int>(std::ceil(1000.0 * range_lo_m / scales[u])))));
    hi[u] = static_cast<std::uint16_t>(std::max(
        0, std::min(65535, static_cast<int>(std::floor(1000.0 * range_hi_m / scales[u])))));
  }
  const auto no_bin = static_cast<std::uint8_t>(map.bins());  // UDepthMap::pixel_bins_row
  for (int v = 0; v < image.height; ++v) {
    const std::uint16_t* row = image.data + static_cast<long>(v) * image.stride;
    const std::uint8_t* bins = map.pixel_bins_row(v);
    std::uint16_t n = 0;  // <= 848
    for (int u = u_left; u <= u_right; ++u) {
      const std::uint16_t mm = row[u];
      n = static_cast<std::uint16_t>(
          n + ((mm >= lo[u]) & (mm <= hi[u]) & (bins[u] != no_bin)));
    }
    row_counts[v] = n;
  }
  const int need = std::max(params.min_row_pixels,
                            static_cast<int>(std::ceil(params.row_fill_fraction *
                                                       (u_right - u_left + 1))));
  // The block of qualifying rows (gaps up to row_gap_px bridged) holding the most pixels;
  // the first such block wins a tie.
  VerticalExtent best;
  int block_top = -1, block_bottom = -1, block_pixels = 0, last_row = -1;
  auto close_block = [&]() {
    if (block_top >= 0 && block_pixels > best.pixels) {
      best.found = true;
      best.v_top = block_top;
      best.v_bottom = block_bottom;
      best.pixels = block_pixels;
    }
  };
  for (int v = 0; v < image.height; ++v) {
    if (row_counts[v] < need) continue;
    if (block_top >= 0 && v - last_row - 1 > params.row_gap_px) {
      close_block();
      block_top = -1;
    }
    if (block_top < 0) {
      block_top = v;
      block_pixels = 0;
    }
    block_bottom = v;
    block_pixels += row_counts[v];
    last_row = v;
  }
  close_block();
  return best;
}

void vertical_box(const VerticalExtent& rows, double x_m, double d_bottom_m,
                  const CameraIntrinsics& k, double& z_m, double& height_m) {
  const double v_center = 0.5 * (rows.v_top + rows.v_bottom);
  z_m = -(v_center - k.cy) * x_m / k.fy;
  height_m = (rows.v_bottom - rows.v_top + 1) * d_bottom_m / k.fy;
}

}  // namespace dodge
