#include "dodge/track/assignment.hpp"

#include <cmath>

namespace dodge {

namespace {
// A forbidden pair costs more than 32 allowed pairs at the maximum cost.
constexpr double kForbiddenCost = 1.0e8;
constexpr double kInfinity = 1.0e300;
constexpr int kN = kMaxAssignmentSize + 1;  // 1-based arrays with a sentinel column 0
}  // namespace

Status solve_assignment(const AssignmentProblem& pr, AssignmentResult& result) {
  if (pr.rows < 0 || pr.rows > kMaxAssignmentSize || pr.cols < 0 || pr.cols > kMaxAssignmentSize)
    return Status::InvalidInput;
  for (int i = 0; i < pr.rows; ++i)
    for (int j = 0; j < pr.cols; ++j)
      if (pr.allowed[i][j] && !(pr.cost[i][j] >= 0.0 && pr.cost[i][j] <= kMaxAssignmentCost))
        return Status::InvalidInput;

  // Square problem of size n: padding rows/columns cost 0, forbidden pairs kForbiddenCost.
  const int n = pr.rows > pr.cols ? pr.rows : pr.cols;
  auto cost = [&](int i, int j) -> double {  // 1-based
    if (i > pr.rows || j > pr.cols) return 0.0;
    return pr.allowed[i - 1][j - 1] ? pr.cost[i - 1][j - 1] : kForbiddenCost;
  };
  double u[kN] = {}, v[kN] = {}, minv[kN] = {};
  int p[kN] = {}, way[kN] = {};
  bool used[kN] = {};
  int iterations = 0;
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    for (int j = 0; j <= n; ++j) {
      minv[j] = kInfinity;
      used[j] = false;
    }
    // Each pass marks one more column used, so at most n + 1 passes per row.
    for (int pass = 0; pass <= n; ++pass) {
      ++iterations;
      used[j0] = true;
      const int i0 = p[j0];
      double delta = kInfinity;
      int j1 = 0;
      for (int j = 1; j <= n; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0, j) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {  // strict: the lowest column wins a tie
          delta = minv[j];
          j1 = j;
        }
      }
      if (j1 == 0) break;  // unreachable for a square problem; keeps the loop bounded
      for (int j = 0; j <= n; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
      if (p[j0] == 0) break;
    }
    // Augment along the path back to the sentinel.
    for (int step = 0; step <= n && j0 != 0; ++step) {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    }
  }

  for (int i = 0; i < kMaxAssignmentSize; ++i) {
    result.row_to_col[i] = -1;
    result.col_to_row[i] = -1;
  }
  result.num_assigned = 0;
  result.total_cost = 0.0;
  result.iterations = iterations;
  for (int j = 1; j <= n; ++j) {
    const int i = p[j];
    if (i < 1 || i > pr.rows || j > pr.cols || !pr.allowed[i - 1][j - 1]) continue;
    result.row_to_col[i - 1] = j - 1;
    result.col_to_row[j - 1] = i - 1;
    ++result.num_assigned;
    result.total_cost += pr.cost[i - 1][j - 1];
  }
  return Status::Ok;
}

}  // namespace dodge
