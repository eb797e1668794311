// The Hungarian assignment (assignment.hpp) against brute force, ties, bounds and validation.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dodge/track/assignment.hpp"

using namespace dodge;

namespace {

// Best (max cardinality, then min cost) over every partial matching of rows to columns.
void brute_force(const AssignmentProblem& p, int row, bool* col_used, int count, double cost,
                 int& best_count, double& best_cost) {
  if (row == p.rows) {
    if (count > best_count || (count == best_count && cost < best_cost - 1e-12)) {
      best_count = count;
      best_cost = cost;
    }
    return;
  }
  brute_force(p, row + 1, col_used, count, cost, best_count, best_cost);  // row unassigned
  for (int c = 0; c < p.cols; ++c) {
    if (col_used[c] || !p.allowed[row][c]) continue;
    col_used[c] = true;
    brute_force(p, row + 1, col_used, count + 1, cost + p.cost[row][c], best_count, best_cost);
    col_used[c] = false;
  }
}

}  // namespace

TEST_CASE("assignment is optimal on random gated problems", "[property]") {
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> size(0, 6);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    AssignmentProblem p;
    p.rows = size(rng);
    p.cols = size(rng);
    const double density = uni(rng);
    for (int r = 0; r < p.rows; ++r)
      for (int c = 0; c < p.cols; ++c) {
        p.allowed[r][c] = uni(rng) < density;
        p.cost[r][c] = trial % 3 == 0 ? std::floor(5.0 * uni(rng)) : 30.0 * uni(rng);  // ties too
      }
    AssignmentResult result;
    REQUIRE(solve_assignment(p, result) == Status::Ok);
    bool used[kMaxAssignmentSize] = {};
    int best_count = -1;
    double best_cost = 0.0;
    brute_force(p, 0, used, 0, 0.0, best_count, best_cost);
    INFO("trial " << trial << ": " << p.rows << " x " << p.cols);
    REQUIRE(result.num_assigned == best_count);
    REQUIRE(result.total_cost == Approx(best_cost).margin(1e-9));
    // Consistent, allowed pairs only.
    for (int r = 0; r < p.rows; ++r) {
      const int c = result.row_to_col[r];
      if (c < 0) continue;
      REQUIRE(p.allowed[r][c]);
      REQUIRE(result.col_to_row[c] == r);
    }
  }
}

TEST_CASE("assignment breaks ties deterministically and stays bounded at 32 x 32") {
  AssignmentProblem p;
  p.rows = p.cols = kMaxAssignmentSize;
  for (int r = 0; r < p.rows; ++r)
    for (int c = 0; c < p.cols; ++c) {
      p.allowed[r][c] = true;
      p.cost[r][c] = 1.0;  // every assignment is optimal
    }
  AssignmentResult a, b;
  REQUIRE(solve_assignment(p, a) == Status::Ok);
  REQUIRE(solve_assignment(p, b) == Status::Ok);
  REQUIRE(a.num_assigned == 32);
  for (int r = 0; r < 32; ++r) REQUIRE(a.row_to_col[r] == b.row_to_col[r]);
  const int n = kMaxAssignmentSize;
  REQUIRE(a.iterations <= n * (n + 1));

  SECTION("a greedy choice would be wrong: the global optimum is found") {
    AssignmentProblem g;
    g.rows = g.cols = 2;
    g.allowed[0][0] = g.allowed[0][1] = g.allowed[1][0] = true;
    g.cost[0][0] = 1.0;  // greedy takes (0,0) and leaves row 1 unmatched
    g.cost[0][1] = 2.0;
    g.cost[1][0] = 2.0;
    AssignmentResult r;
    REQUIRE(solve_assignment(g, r) == Status::Ok);
    REQUIRE(r.num_assigned == 2);
    REQUIRE(r.row_to_col[0] == 1);
    REQUIRE(r.row_to_col[1] == 0);
  }
  SECTION("nothing allowed: nothing assigned") {
    AssignmentProblem e;
    e.rows = 3;
    e.cols = 4;
    AssignmentResult r;
    REQUIRE(solve_assignment(e, r) == Status::Ok);
    REQUIRE(r.num_assigned == 0);
    for (int i = 0; i < 3; ++i) REQUIRE(r.row_to_col[i] == -1);
  }
}

TEST_CASE("assignment rejects bad problems without touching the result") {
  AssignmentProblem p;
  p.rows = p.cols = 2;
  p.allowed[0][0] = true;
  AssignmentResult r;
  r.num_assigned = 42;
  SECTION("too many rows") { p.rows = kMaxAssignmentSize + 1; }
  SECTION("negative size") { p.cols = -1; }
  SECTION("NaN cost") { p.cost[0][0] = NAN; }
  SECTION("negative cost") { p.cost[0][0] = -1.0; }
  SECTION("cost above the bound") { p.cost[0][0] = 2.0 * kMaxAssignmentCost; }
  REQUIRE(solve_assignment(p, r) == Status::InvalidInput);
  REQUIRE(r.num_assigned == 42);
}
