#include "dodge/map/free_space.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/map/nearest_cells.hpp"
#include "dodge/math/symmetric.hpp"
#include "dodge/validate.hpp"

namespace dodge {

namespace {
// Marks along a ray are this fraction of a cell apart: no cell the ray crosses is skipped by
// more than a corner.
constexpr double kRayStepCells = 0.5;
constexpr double kMetresPerDepthUnit = 1e-3;  // depth images are in millimetres

std::int32_t key_of(double x_m, double cell_m) {
  return static_cast<std::int32_t>(std::floor(x_m / cell_m));
}
}  // namespace

FreeSpace::FreeSpace(const FreeSpaceParams& params)
    : params_(params), init_status_(validate(params)) {
  if (init_status_ == Status::Ok) side_ = params_.window_side_cells;
}

void FreeSpace::reset() {
  for (FreeCell& c : cells_) c = FreeCell{};
  info_ = FreeSpaceInfo{};
  has_time_ = false;
  t_s_ = 0.0;
}

int FreeSpace::slot_index(std::int32_t ix, std::int32_t iy) const {
  const int i = static_cast<int>(((ix % side_) + side_) % side_);
  const int j = static_cast<int>(((iy % side_) + side_) % side_);
  return j * side_ + i;
}

bool FreeSpace::known_free(std::int32_t ix, std::int32_t iy) const {
  const FreeCell& c = cells_[slot_index(ix, iy)];
  return c.valid && c.ix == ix && c.iy == iy && t_s_ - c.seen_free_t_s <= params_.keep_time_s;
}

bool FreeSpace::seen_free(double x_w, double y_w) const {
  if (!has_time_ || !(std::fabs(x_w) <= kMaxFreeSpaceCoordinateM) ||
      !(std::fabs(y_w) <= kMaxFreeSpaceCoordinateM))
    return false;
  return known_free(key_of(x_w, params_.cell_size_m), key_of(y_w, params_.cell_size_m));
}

Status FreeSpace::frontier_boxes_near(const Vec3& p_w, double radius_m, double half_height_m,
                                      int max_boxes, StaticBoxList* out) const {
  const double cell = params_.cell_size_m;
  if (out == nullptr || !all_finite(p_w) || !(std::fabs(p_w.x()) <= kMaxFreeSpaceCoordinateM) ||
      !(std::fabs(p_w.y()) <= kMaxFreeSpaceCoordinateM) ||
      !(std::isfinite(radius_m) && radius_m > 0.0) ||
      !(std::isfinite(half_height_m) && half_height_m > 0.0) ||
      !(2.0 * radius_m + 2.0 * cell <= side_ * cell))
    return Status::InvalidInput;
  if (!has_time_) return Status::Ok;
  NearestCells<kMaxStaticBoxes> nearest(std::min(max_boxes, kMaxStaticBoxes - out->size()));
  const std::int32_t reach = static_cast<std::int32_t>(std::ceil(radius_m / cell)) + 1;
  const std::int32_t cx = key_of(p_w.x(), cell), cy = key_of(p_w.y(), cell);
  for (std::int32_t iy = cy - reach; iy <= cy + reach; ++iy)
    for (std::int32_t ix = cx - reach; ix <= cx + reach; ++ix) {
      if (known_free(ix, iy)) continue;
      if (!known_free(ix - 1, iy) && !known_free(ix + 1, iy) && !known_free(ix, iy - 1) &&
          !known_free(ix, iy + 1))
        continue;
      const NearCell c{cell_square_distance_m(ix, iy, cell, p_w), ix, iy, slot_index(ix, iy)};
      if (c.distance_m <= radius_m) nearest.offer(c);
    }
  nearest.sort();
  for (int k = 0; k < nearest.size(); ++k) {
    const NearCell& c = nearest[k];
    StaticBox b;
    b.min_w = Vec3(c.ix * cell, c.iy * cell, p_w.z() - half_height_m);
    b.max_w = Vec3((c.ix + 1) * cell, (c.iy + 1) * cell, p_w.z() + half_height_m);
    b.id = kFrontierBoxIdBase + c.slot;
    b.unknown = true;
    out->push_back(b);
  }
  return nearest.overflowed() ? Status::CapacityExceeded : Status::Ok;
}

double FreeSpace::column_free_length(const DepthImageView& frame, int u,
                                     const Vec3& column_w) const {
  const double band = params_.band_half_height_m, range = params_.max_range_m;
  // Squared horizontal distances: one square root per column.
  double reach_sq = 0.0, block_sq = INFINITY;
  for (int v = 0; v < frame.height; v += params_.row_step_px) {
    const std::uint16_t raw = frame.at(u, v);
    if (raw == 0) continue;  // no data: proves and blocks nothing
    double d = raw * kMetresPerDepthUnit;
    const bool beyond = d > range;
    if (beyond) d = range;
    // Eq. 3 through the pose: the pixel's offset from the camera in W is d times its ray.
    const Vec3 offset_w = d * (column_w + row_w_[v]);
    const double horizontal_sq = offset_w.x() * offset_w.x() + offset_w.y() * offset_w.y();
    const double height = std::fabs(offset_w.z());
    if (height <= band) {
      reach_sq = std::fmax(reach_sq, horizontal_sq);
      if (!beyond) block_sq = std::fmin(block_sq, horizontal_sq);
    } else {
      // A straight ray from the camera: it leaves the band at band / height of its length.
      const double part = band / height;
      reach_sq = std::fmax(reach_sq, horizontal_sq * part * part);
    }
  }
  return std::fmax(0.0, std::sqrt(std::fmin(reach_sq, block_sq)) - params_.end_margin_m);
}

void FreeSpace::mark(std::int32_t ix, std::int32_t iy, const Vec3& camera_w) {
  FreeCell& c = cells_[slot_index(ix, iy)];
  if (c.valid && (c.ix != ix || c.iy != iy) && t_s_ - c.seen_free_t_s <= params_.keep_time_s) {
    // Another key still known free: the one nearer the camera keeps the slot.
    const double cell = params_.cell_size_m;
    const double rx = (c.ix + 0.5) * cell - camera_w.x(), ry = (c.iy + 0.5) * cell - camera_w.y();
    const double nx = (ix + 0.5) * cell - camera_w.x(), ny = (iy + 0.5) * cell - camera_w.y();
    if (rx * rx + ry * ry <= nx * nx + ny * ny) {
      ++info_.num_rejected;
      return;
    }
  }
  c.valid = true;
  c.ix = ix;
  c.iy = iy;
  c.seen_free_t_s = t_s_;
  ++info_.num_marked;
}

void FreeSpace::mark_disc(const Vec3& centre_w, double radius_m) {
  const double cell = params_.cell_size_m;
  const std::int32_t reach = static_cast<std::int32_t>(std::ceil(radius_m / cell));
  const std::int32_t cx = key_of(centre_w.x(), cell), cy = key_of(centre_w.y(), cell);
  for (std::int32_t iy = cy - reach; iy <= cy + reach; ++iy)
    for (std::int32_t ix = cx - reach; ix <= cx + reach; ++ix) {
      // Cells whose centre lies in the disc.
      const double dx = (ix + 0.5) * cell - centre_w.x(), dy = (iy + 0.5) * cell - centre_w.y();
      if (dx * dx + dy * dy <= radius_m * radius_m) mark(ix, iy, centre_w);
    }
}

void FreeSpace::mark_ray(const Vec3& camera_w, double dx, double dy, double length_m) {
  const double cell = params_.cell_size_m, step = kRayStepCells * cell;
  const int steps = static_cast<int>(std::floor(length_m / step));
  std::int32_t last_ix = 0, last_iy = 0;
  bool has_last = false;
  for (int i = 0; i <= steps; ++i) {
    const double s = i * step;
    const std::int32_t ix = key_of(camera_w.x() + s * dx, cell);
    const std::int32_t iy = key_of(camera_w.y() + s * dy, cell);
    if (has_last && ix == last_ix && iy == last_iy) continue;
    mark(ix, iy, camera_w);
    last_ix = ix;
    last_iy = iy;
    has_last = true;
  }
}

Status FreeSpace::update(const DepthImageView& frame, const CameraIntrinsics& k,
                         const PoseEstimate& pose) {
  if (init_status_ != Status::Ok || validate(frame) != Status::Ok || validate(k) != Status::Ok ||
      validate(pose) != Status::Ok || !(std::fabs(pose.p_w.x()) <= kMaxFreeSpaceCoordinateM) ||
      !(std::fabs(pose.p_w.y()) <= kMaxFreeSpaceCoordinateM) ||
      (has_time_ && pose.t_s < t_s_))
    return Status::InvalidInput;  // info_ too stays as it was
  if (has_time_ && pose.t_s == t_s_) return info_.status = Status::Ok;
  const long frames = info_.frames + 1;
  info_ = FreeSpaceInfo{};
  info_.frames = frames;
  info_.t_s = pose.t_s;
  has_time_ = true;
  t_s_ = pose.t_s;

  const Mat3 r_wb = pose.q_wb.toRotationMatrix();
  mark_disc(pose.p_w, params_.own_radius_m);
  // A pixel's ray in W is its column's part plus its row's (eq. 3 is linear in u and v).
  for (int v = 0; v < frame.height; v += params_.row_step_px)
    row_w_[v] = r_wb * Vec3(0.0, 0.0, -(v - k.cy) / k.fy);
  for (int u = 0; u < frame.width; u += params_.column_step_px) {
    const Vec3 column_w = r_wb * Vec3(1.0, -(u - k.cx) / k.fx, 0.0);
    const double length = column_free_length(frame, u, column_w);
    if (!(length > 0.0)) continue;
    // The column's principal-row ray, horizontal in W.
    const double norm = std::hypot(column_w.x(), column_w.y());
    if (!(norm > 1e-6)) continue;  // looking straight up or down
    ++info_.num_rays;
    mark_ray(pose.p_w, column_w.x() / norm, column_w.y() / norm, length);
  }
  return info_.status = Status::Ok;
}

}  // namespace dodge
