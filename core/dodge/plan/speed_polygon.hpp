#pragma once
// The horizontal speed limit ‖(vx, vy)‖ <= max_vxy as linear rows (a user's "max speed" is a
// norm, not a per-axis box, which let the MAV fly sqrt(2) x faster diagonally). A regular
// 2·kSpeedPolygonRows-gon inscribed in the circle of radius max_vxy: the two-sided rows
//   -b <= cos(theta_j) vx + sin(theta_j) vy <= b,   theta_j = j·pi / kSpeedPolygonRows,
//   b = max_vxy · cos(pi / (2 · kSpeedPolygonRows)),
// never allow more than max_vxy and allow at least b (92 % of it for the octagon) in every
// direction.
#include <cmath>

#include "dodge/math/angles.hpp"

namespace dodge::plan {

inline constexpr int kSpeedPolygonRows = 4;  // an octagon

struct SpeedPolygonRow {
  double cos_theta = 1.0, sin_theta = 0.0;
};

inline SpeedPolygonRow speed_polygon_row(int j) {
  const double theta = j * kPi / kSpeedPolygonRows;
  return {std::cos(theta), std::sin(theta)};
}

inline double speed_polygon_bound(double max_vxy) {
  return max_vxy * std::cos(kPi / (2.0 * kSpeedPolygonRows));
}

}  // namespace dodge::plan
