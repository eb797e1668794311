#pragma once
// Global minimum-cost assignment of rows (tracks) to columns (detections) over allowed (gated)
// pairs: the Hungarian method (Kuhn–Munkres, shortest augmenting paths with potentials),
// O(n³) with n ≤ 32, so bounded at ~33 000 inner steps. It maximises the number of assigned
// allowed pairs first and minimises their total cost second. Ties go to the lowest column
// index (strict comparisons, fixed loop order), so the result is deterministic.
#include "dodge/capacity.hpp"
#include "dodge/status.hpp"

namespace dodge {

inline constexpr int kMaxAssignmentSize = kMaxTracks > kMaxDetections ? kMaxTracks : kMaxDetections;
// Allowed costs must lie in [0, kMaxAssignmentCost]: a forbidden pair costs more than any
// sum of allowed ones, which is what makes cardinality come first.
inline constexpr double kMaxAssignmentCost = 1.0e4;

struct AssignmentProblem {
  int rows = 0;
  int cols = 0;
  double cost[kMaxAssignmentSize][kMaxAssignmentSize] = {};
  bool allowed[kMaxAssignmentSize][kMaxAssignmentSize] = {};
};

struct AssignmentResult {
  int row_to_col[kMaxAssignmentSize] = {};  // −1: unassigned
  int col_to_row[kMaxAssignmentSize] = {};  // −1: unassigned
  int num_assigned = 0;
  double total_cost = 0.0;  // over the assigned allowed pairs
  int iterations = 0;       // augmenting-path steps (≤ n (n + 1))
};

// InvalidInput (result untouched) when rows/cols are outside [0, 32] or an allowed cost is
// not finite or outside [0, kMaxAssignmentCost].
Status solve_assignment(const AssignmentProblem& problem, AssignmentResult& result);

}  // namespace dodge
