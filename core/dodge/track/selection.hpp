#pragma once
// Selection of the obstacles most relevant to the MAV (paper §V-A: the two closest are fed to
// the MPC): ranked by the smallest predicted clearance over the horizon.
#include "dodge/prediction.hpp"

namespace dodge {

// min over stages k of ‖p_o^k − p_mav^k‖ − max(a, b, c): a lower bound on the distance from the
// MAV's centre to the ellipsoid's surface. `mav` holds one position (held over the horizon) or
// one per stage k = 0..N; with fewer, the last one is held.
double predicted_clearance(const PredictedObstacle& obstacle, const MavPath& mav);

// Keeps `list` the k best of all offered obstacles, sorted by ascending clearance, ties by
// ascending id (deterministic). `clearances` runs parallel to `list`. 1 ≤ k ≤ capacity.
void offer_ranked(const PredictedObstacle& obstacle, double clearance, int k,
                  PredictedObstacleList& list, double (&clearances)[kMaxMpcObstacles]);

}  // namespace dodge
