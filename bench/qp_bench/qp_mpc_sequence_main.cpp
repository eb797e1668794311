// dodge-qp-mpc-sequence [cold|warm] [REPEATS]: solves BM_QpSolve's sequence of 30 MPC-shaped QPs
// (mpc_like_qp.hpp, seed 1) REPEATS times, cold or warm-started from the shifted previous active
// set, and prints iterations and objectives. A deterministic driver for instruction counts:
//   valgrind --tool=callgrind --toggle-collect='*solve_one*' dodge-qp-mpc-sequence warm 1
// counts only the timed solves (divide by 30 for one solve).
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <memory>
#include <vector>

#include "dodge/plan/mpc_qp_solver.hpp"
#include "mpc_like_qp.hpp"

namespace {
constexpr int kN = dodge::plan::kMaxQpVars;  // the MPC's instance (compiled once in core)
constexpr int kM = dodge::plan::kMaxQpRows;  // as BM_QpSolve
using Solver = dodge::qp::QpSolver<kN, kM>;
using Data = dodge::qp::QpData<kN, kM>;
using ActiveSet = dodge::qp::QpActiveSet<kN, kM>;

// Not inlined, so that callgrind can count exactly the solves (--toggle-collect='*solve_one*').
__attribute__((noinline)) dodge::qp::QpStatus solve_one(Solver& solver, const Data& data,
                                                        const ActiveSet* warm) {
  return solver.solve(data, warm);
}
}  // namespace

int main(int argc, char** argv) {
  const bool warm = argc > 1 && std::strcmp(argv[1], "warm") == 0;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 1;
  const auto seq = dodge::qp::bench::make_mpc_like_sequence<kN, kM>(1, 30);
  const auto& qps = seq.qps;
  const auto& starts = seq.warm;
  auto solver = std::make_unique<Solver>();
  long iterations = 0;
  double objective_sum = 0.0;
  int failures = 0;
  for (int r = 0; r < repeats; ++r)
    for (size_t i = 0; i < qps.size(); ++i) {
      if (solve_one(*solver, *qps[i], warm ? &starts[i] : nullptr) != dodge::qp::QpStatus::Solved)
        ++failures;
      iterations += solver->info().iterations;
      objective_sum += solver->info().objective;
    }
  const double solves = double(repeats) * double(qps.size());
  std::printf("%s: %d x %zu solves, %.2f iterations per solve, objective sum %.12g, %d not solved\n",
              warm ? "warm" : "cold", repeats, qps.size(), double(iterations) / solves,
              objective_sum / repeats, failures);
  return failures == 0 ? 0 : 1;
}
