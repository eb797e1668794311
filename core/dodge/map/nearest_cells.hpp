#pragma once
// The grid cells nearest to a point, for StaticMap::boxes_near and FreeSpace::
// frontier_boxes_near: a cell's horizontal distance to the point, and a bounded set that keeps
// the `capacity` nearest (ties by key, ix then iy) as a max-heap, the farthest kept on top.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "dodge/types.hpp"

namespace dodge {

// Horizontal distance from p_w to the square of cell (ix, iy) of edge cell_m (0 inside it).
inline double cell_square_distance_m(std::int32_t ix, std::int32_t iy, double cell_m,
                                     const Vec3& p_w) {
  const double dx = std::fmax(0.0, std::fmax(ix * cell_m - p_w.x(), p_w.x() - (ix + 1) * cell_m));
  const double dy = std::fmax(0.0, std::fmax(iy * cell_m - p_w.y(), p_w.y() - (iy + 1) * cell_m));
  return std::hypot(dx, dy);
}

struct NearCell {
  double distance_m = 0.0;
  std::int32_t ix = 0, iy = 0;
  int slot = 0;
};

inline bool nearer(const NearCell& a, const NearCell& b) {
  if (a.distance_m != b.distance_m) return a.distance_m < b.distance_m;
  if (a.ix != b.ix) return a.ix < b.ix;
  return a.iy < b.iy;
}

template <int N>
class NearestCells {
 public:
  explicit NearestCells(int capacity) : capacity_(capacity < N ? (capacity > 0 ? capacity : 0) : N) {}

  // Kept while there is room, or in place of the farthest kept when nearer; a candidate
  // dropped either way marks the set overflowed.
  void offer(const NearCell& c) {
    if (kept_ < capacity_) {
      heap_[kept_++] = c;
      std::push_heap(heap_, heap_ + kept_, nearer);
      return;
    }
    overflowed_ = true;
    if (kept_ > 0 && nearer(c, heap_[0])) {
      std::pop_heap(heap_, heap_ + kept_, nearer);
      heap_[kept_ - 1] = c;
      std::push_heap(heap_, heap_ + kept_, nearer);
    }
  }
  // Nearest first; once, after the last offer.
  void sort() { std::sort_heap(heap_, heap_ + kept_, nearer); }

  bool overflowed() const { return overflowed_; }
  int size() const { return kept_; }
  const NearCell& operator[](int i) const { return heap_[i]; }

 private:
  NearCell heap_[N];
  int kept_ = 0;
  int capacity_;
  bool overflowed_ = false;
};

}  // namespace dodge
