#include "dodge/map/route_planner.hpp"

#include <algorithm>
#include <cmath>

#include "dodge/math/symmetric.hpp"

namespace dodge {

namespace {
constexpr std::uint8_t kFree = 0;
constexpr std::uint8_t kBlocked = 1;  // within blocked_clearance_m of a mapped cell
constexpr std::uint8_t kMapped = 2;   // a mapped cell itself
constexpr std::uint8_t kUnseen = 0, kOpen = 1, kClosed = 2;
// After the search: a route cell or one of its 8 neighbours (the route's corridor).
constexpr std::uint8_t kCorridor = 3;
constexpr double kSqrt2 = 1.4142135623730951;
// Samples per cell along a line of sight: a line cannot step over a cell's corner unseen.
constexpr double kLineSamplesPerCell = 4.0;
// 8-connected neighbours: (di, dj).
constexpr int kNeighbours[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1},
                                   {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
}  // namespace

RoutePlanner::RoutePlanner(const RouteParams& params)
    : params_(params), init_status_(validate(params)) {}

void RoutePlanner::reset() {
  prev_count_ = 0;
  path_.clear();
  info_ = RouteInfo{};
}

Status RoutePlanner::set_window(const StaticMap& map, const Vec3& mav_p_w) {
  const double cell = map.params().cell_size_m;
  if (!(cell > 0.0) || std::ceil(params_.proximity_m / cell) > kMaxRouteStencilHalf)
    return Status::InvalidInput;
  // The window cannot be wider than the map's own ring of slots.
  window_.side = std::min(params_.window_side_cells, map.side());
  window_.cell_m = cell;
  window_.ix0 = static_cast<std::int32_t>(std::floor(mav_p_w.x() / cell)) - window_.side / 2;
  window_.iy0 = static_cast<std::int32_t>(std::floor(mav_p_w.y() / cell)) - window_.side / 2;
  return Status::Ok;
}

int RoutePlanner::local_of(double x_w, double y_w) const {
  const auto i = static_cast<std::int64_t>(std::floor(x_w / window_.cell_m)) - window_.ix0;
  const auto j = static_cast<std::int64_t>(std::floor(y_w / window_.cell_m)) - window_.iy0;
  if (i < 0 || j < 0 || i >= window_.side || j >= window_.side) return -1;
  return static_cast<int>(j * window_.side + i);
}

Vec3 RoutePlanner::cell_centre(int local, double z_m) const {
  const int i = local % window_.side, j = local / window_.side;
  return Vec3((window_.ix0 + i + 0.5) * window_.cell_m, (window_.iy0 + j + 0.5) * window_.cell_m,
              z_m);
}

void RoutePlanner::stamp_costs(const StaticMap& map, double z_lo_m, double z_hi_m) {
  const int side = window_.side, n = side * side;
  std::fill(occupancy_, occupancy_ + n, kFree);
  std::fill(extra_cost_, extra_cost_ + n, 0.0);
  std::fill(preferred_, preferred_ + n, std::uint8_t{0});
  std::fill(unknown_, unknown_ + n, std::uint8_t{0});
  const double cell = window_.cell_m;
  const int reach = static_cast<int>(std::ceil(params_.proximity_m / cell)) + 1;
  info_.mapped_cells = 0;
  const double band_lo = z_lo_m - params_.height_band_m, band_hi = z_hi_m + params_.height_band_m;
  const std::uint16_t band = map.slab_mask(band_lo, band_hi);
  for (int s = 0; s < map.slot_count(); ++s) {
    const StaticCell& c = map.slot(s);
    if (!map.reported(c)) continue;
    // Its occupied slabs meet the band, and its seen extent does too.
    if (!(c.slabs & band) || c.z_max_m < band_lo || c.z_min_m > band_hi) continue;
    const std::int64_t ci = static_cast<std::int64_t>(c.ix) - window_.ix0;
    const std::int64_t cj = static_cast<std::int64_t>(c.iy) - window_.iy0;
    if (ci < -reach || cj < -reach || ci >= side + reach || cj >= side + reach) continue;
    ++info_.mapped_cells;
    for (int dj = -reach; dj <= reach; ++dj) {
      const std::int64_t j = cj + dj;
      if (j < 0 || j >= side) continue;
      for (int di = -reach; di <= reach; ++di) {
        const std::int64_t i = ci + di;
        if (i < 0 || i >= side) continue;
        const int local = static_cast<int>(j * side + i);
        if (di == 0 && dj == 0) {
          occupancy_[local] = kMapped;
          extra_cost_[local] = std::max(extra_cost_[local], params_.proximity_cost);
          continue;
        }
        // From this cell's centre, where the MAV would be, to the mapped cell's square.
        const double gx = cell * std::max(0.0, std::abs(di) - 0.5);
        const double gy = cell * std::max(0.0, std::abs(dj) - 0.5);
        const double gap = std::sqrt(gx * gx + gy * gy);
        if (gap >= params_.proximity_m) continue;
        if (gap < params_.blocked_clearance_m && occupancy_[local] == kFree)
          occupancy_[local] = kBlocked;
        extra_cost_[local] =
            std::max(extra_cost_[local], params_.proximity_cost * (1.0 - gap / params_.proximity_m));
      }
    }
  }
  for (int k = 0; k < prev_count_; ++k) {
    const std::int64_t i = static_cast<std::int64_t>(prev_ix_[k]) - window_.ix0;
    const std::int64_t j = static_cast<std::int64_t>(prev_iy_[k]) - window_.iy0;
    if (i >= 0 && j >= 0 && i < side && j < side) preferred_[j * side + i] = 1;
  }
}

void RoutePlanner::stamp_unknown(const FreeSpace& known_free) {
  const int n = window_.side * window_.side;
  info_.unknown_cells = 0;
  for (int local = 0; local < n; ++local) {
    if (occupancy_[local] != kFree) continue;
    const Vec3 c = cell_centre(local, 0.0);
    if (known_free.seen_free(c.x(), c.y())) continue;
    unknown_[local] = 1;
    ++info_.unknown_cells;
  }
}

// Unblocked: the line meets no mapped cell, and blocked cells only in one run at its start
// and one at its end (the MAV or the goal near a wall), not in between; with in_corridor,
// blocked cells of the route's corridor count as free (a door narrower than twice the blocked
// clearance, which the route goes through).
bool RoutePlanner::line_unblocked(const Vec3& from_w, const Vec3& to_w, bool in_corridor) const {
  const double dx = to_w.x() - from_w.x(), dy = to_w.y() - from_w.y();
  const double length = std::sqrt(dx * dx + dy * dy);
  const int samples =
      1 + static_cast<int>(std::ceil(length / window_.cell_m * kLineSamplesPerCell));
  bool left_start_run = false, in_end_run = false;
  for (int k = 0; k <= samples; ++k) {
    const double a = static_cast<double>(k) / samples;
    const int local = local_of(from_w.x() + a * dx, from_w.y() + a * dy);
    if (local < 0) continue;  // outside the window: nothing known there
    const std::uint8_t o = occupancy_[local];
    if (o == kMapped) return false;
    if (o == kBlocked && !(in_corridor && state_[local] == kCorridor)) {
      if (left_start_run) in_end_run = true;
    } else {
      if (in_end_run) return false;
      left_start_run = true;
    }
  }
  return true;
}

double RoutePlanner::step_cost(int to, bool diagonal) const {
  double c = window_.cell_m * (diagonal ? kSqrt2 : 1.0) * (1.0 + extra_cost_[to]);
  if (occupancy_[to] != kFree) c *= params_.blocked_cost;
  if (unknown_[to]) c *= params_.unknown_cost;
  if (preferred_[to]) c *= 1.0 - params_.hysteresis;
  return c;
}

// Octile distance at the cheapest step cost: admissible, so A* returns a cheapest route.
double RoutePlanner::heuristic(int from, int to) const {
  const int di = std::abs(from % window_.side - to % window_.side);
  const int dj = std::abs(from / window_.side - to / window_.side);
  const int lo = std::min(di, dj), hi = std::max(di, dj);
  return window_.cell_m * ((hi - lo) + kSqrt2 * lo) * (1.0 - params_.hysteresis);
}

bool RoutePlanner::heap_less(int a, int b) const {
  return f_[a] < f_[b] || (f_[a] == f_[b] && a < b);
}

void RoutePlanner::heap_sift_up(int pos) {
  const int cell = heap_[pos];
  while (pos > 0) {
    const int up = (pos - 1) / 2;
    if (!heap_less(cell, heap_[up])) break;
    heap_[pos] = heap_[up];
    heap_pos_[heap_[pos]] = pos;
    pos = up;
  }
  heap_[pos] = cell;
  heap_pos_[cell] = pos;
}

void RoutePlanner::heap_sift_down(int pos) {
  const int cell = heap_[pos];
  for (;;) {
    int child = 2 * pos + 1;
    if (child >= heap_size_) break;
    if (child + 1 < heap_size_ && heap_less(heap_[child + 1], heap_[child])) ++child;
    if (!heap_less(heap_[child], cell)) break;
    heap_[pos] = heap_[child];
    heap_pos_[heap_[pos]] = pos;
    pos = child;
  }
  heap_[pos] = cell;
  heap_pos_[cell] = pos;
}

void RoutePlanner::heap_push_or_decrease(int cell) {
  if (state_[cell] == kOpen) {
    heap_sift_up(heap_pos_[cell]);
    return;
  }
  state_[cell] = kOpen;
  heap_[heap_size_] = cell;
  heap_sift_up(heap_size_++);
}

int RoutePlanner::heap_pop() {
  const int top = heap_[0];
  --heap_size_;
  if (heap_size_ > 0) {
    heap_[0] = heap_[heap_size_];
    heap_pos_[heap_[0]] = 0;
    heap_sift_down(0);
  }
  return top;
}

void RoutePlanner::search(int start, int target) {
  const int side = window_.side, n = side * side;
  std::fill(state_, state_ + n, kUnseen);
  heap_size_ = 0;
  g_[start] = 0.0;
  f_[start] = heuristic(start, target);
  parent_[start] = -1;
  heap_push_or_decrease(start);
  info_.expanded = 0;
  while (heap_size_ > 0) {
    const int cell = heap_pop();
    state_[cell] = kClosed;
    ++info_.expanded;
    if (cell == target) return;
    const int i = cell % side, j = cell / side;
    for (int k = 0; k < 8; ++k) {
      const int ni = i + kNeighbours[k][0], nj = j + kNeighbours[k][1];
      if (ni < 0 || nj < 0 || ni >= side || nj >= side) continue;
      const int next = nj * side + ni;
      if (state_[next] == kClosed) continue;
      const double g = g_[cell] + step_cost(next, k >= 4);
      if (state_[next] == kOpen && !(g < g_[next])) continue;
      g_[next] = g;
      f_[next] = g + heuristic(next, target);
      parent_[next] = cell;
      heap_push_or_decrease(next);
    }
  }
}

void RoutePlanner::keep_route(int target, const Vec3& mav_p_w, const Vec3& target_w,
                              double goal_z_m, Vec3* waypoint_w) {
  // The route target -> start through the parents, into heap_ (free after the search).
  int count = 0;
  for (int c = target; c >= 0; c = parent_[c]) heap_[count++] = c;
  std::reverse(heap_, heap_ + count);
  info_.path_cells = count;
  info_.path_length_m = 0.0;
  for (int k = 1; k < count; ++k)
    info_.path_length_m += (cell_centre(heap_[k], 0.0) - cell_centre(heap_[k - 1], 0.0)).norm();
  path_.clear();
  prev_count_ = 0;
  for (int k = 0; k < count && k < kMaxRoutePath; ++k) {
    path_.push_back(cell_centre(heap_[k], goal_z_m));
    prev_ix_[k] = window_.ix0 + heap_[k] % window_.side;
    prev_iy_[k] = window_.iy0 + heap_[k] / window_.side;
    ++prev_count_;
  }
  // The farthest route cell within lookahead_m that the MAV sees in an unblocked line, the
  // route's corridor counting as free.
  const int side = window_.side;
  for (int k = 0; k < count; ++k) {
    const int i = heap_[k] % side, j = heap_[k] / side;
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di)
        if (i + di >= 0 && i + di < side && j + dj >= 0 && j + dj < side)
          state_[(j + dj) * side + (i + di)] = kCorridor;
  }
  Vec3 best = count > 1 ? cell_centre(heap_[1], goal_z_m) : target_w;
  double along = 0.0;
  for (int k = 1; k < count; ++k) {
    const Vec3 a = cell_centre(heap_[k - 1], goal_z_m), b = cell_centre(heap_[k], goal_z_m);
    along += (b - a).head<2>().norm();
    if (along > params_.lookahead_m) break;
    const Vec3 point = heap_[k] == target ? target_w : b;
    if (line_unblocked(mav_p_w, point, true)) best = point;
  }
  *waypoint_w = best;
}

Status RoutePlanner::plan(const StaticMap& map, const Vec3& mav_p_w, const Vec3& goal_w,
                          Vec3* waypoint_w, const FreeSpace* known_free) {
  if (waypoint_w == nullptr) return Status::InvalidInput;
  if (init_status_ != Status::Ok || !all_finite(mav_p_w) || !all_finite(goal_w) ||
      std::fabs(mav_p_w.x()) > kMaxStaticMapCoordinateM ||
      std::fabs(mav_p_w.y()) > kMaxStaticMapCoordinateM ||
      set_window(map, mav_p_w) != Status::Ok) {
    *waypoint_w = goal_w;
    info_.status = Status::InvalidInput;
    return Status::InvalidInput;
  }
  info_ = RouteInfo{};
  // The goal, clamped into the window (just inside its far edge).
  const double lo_x = window_.ix0 * window_.cell_m, lo_y = window_.iy0 * window_.cell_m;
  const double span = window_.side * window_.cell_m, inset = 0.5 * window_.cell_m;
  Vec3 target_w = goal_w;
  target_w.x() = std::clamp(goal_w.x(), lo_x + inset, lo_x + span - inset);
  target_w.y() = std::clamp(goal_w.y(), lo_y + inset, lo_y + span - inset);
  info_.goal_clamped = target_w.x() != goal_w.x() || target_w.y() != goal_w.y();

  stamp_costs(map, std::min(mav_p_w.z(), goal_w.z()), std::max(mav_p_w.z(), goal_w.z()));
  const int start = local_of(mav_p_w.x(), mav_p_w.y());
  const int target = local_of(target_w.x(), target_w.y());
  if (start == target || line_unblocked(mav_p_w, target_w, false)) {
    info_.direct = true;
    prev_count_ = 0;
    path_.clear();
    *waypoint_w = goal_w;
  } else {
    // Only the search reads it: a direct line costs nothing of it.
    if (known_free != nullptr) stamp_unknown(*known_free);
    search(start, target);
    keep_route(target, mav_p_w, target_w, goal_w.z(), waypoint_w);
    // The route's last visible point is the window's edge toward a far goal: head for the
    // goal itself once the line to that edge point is clear.
    if (info_.goal_clamped && *waypoint_w == target_w) *waypoint_w = goal_w;
    waypoint_w->z() = goal_w.z();
  }
  info_.waypoint_w = *waypoint_w;
  info_.status = Status::Ok;
  return Status::Ok;
}

}  // namespace dodge
