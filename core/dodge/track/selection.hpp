#pragma once
// Selection of the obstacles most relevant to the MAV (paper §V-A: the two closest are fed to
// the MPC): ranked by the smallest predicted clearance over the horizon.
#include "dodge/prediction.hpp"

namespace dodge {

// min over stages k of ‖p_o^k − p_mav^k‖ − max(a, b, c): a lower bound on the distance from the
// MAV's centre to the ellipsoid's surface. `mav` holds one position (held over the horizon) or
// one per stage k = 0..N; with fewer, the last one is held.
double predicted_clearance(const PredictedObstacle& obstacle, const MavPath& mav);

// Where an offered obstacle ranks: by its class first (0 before 1; RelevantTracks::DynamicFirst
// puts the settled static tracks in class 1, so they only take the slots the others leave),
// then by ascending clearance, then by ascending id (deterministic).
struct SelectionKey {
  int rank_class = 0;
  double clearance = 0.0;
};

// Keeps `list` the k best of all offered obstacles, sorted by SelectionKey. `keys` runs
// parallel to `list`. 1 ≤ k ≤ capacity.
void offer_ranked(const PredictedObstacle& obstacle, const SelectionKey& key, int k,
                  PredictedObstacleList& list, SelectionKey (&keys)[kMaxMpcObstacles]);

}  // namespace dodge
