#include "dodge/track/selection.hpp"

#include <cmath>

namespace dodge {

double predicted_clearance(const PredictedObstacle& o, const MavPath& mav) {
  const double extent = o.semi_axes.maxCoeff();
  double best = INFINITY;
  for (int k = 0; k <= o.num_stages; ++k) {
    const int m = k < mav.size() ? k : mav.size() - 1;
    const double d = (o.p_w[k] - mav[m]).norm();
    if (d < best) best = d;
  }
  return best - extent;
}

void offer_ranked(const PredictedObstacle& o, const SelectionKey& key, int k,
                  PredictedObstacleList& list, SelectionKey (&keys)[kMaxMpcObstacles]) {
  auto before = [&](int i) {  // does the offered obstacle rank before list[i]?
    if (key.rank_class != keys[i].rank_class) return key.rank_class < keys[i].rank_class;
    return key.clearance < keys[i].clearance ||
           (key.clearance == keys[i].clearance && o.id < list[i].id);
  };
  int pos = list.size();
  while (pos > 0 && before(pos - 1)) --pos;
  if (pos >= k) return;
  if (list.size() < k) list.resize(list.size() + 1);
  for (int i = list.size() - 1; i > pos; --i) {
    list[i] = list[i - 1];
    keys[i] = keys[i - 1];
  }
  list[pos] = o;
  keys[pos] = key;
}

}  // namespace dodge
