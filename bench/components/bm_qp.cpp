// BM_QpSolve: the QP solver on MPC-shaped QPs (bench/qp_bench/mpc_like_qp.hpp: n = 107, m = 400,
// a closed-loop sequence of 30 steps), cold and warm-started from the previous step's shifted
// active set. Reports iterations and active constraints per solve as counters.
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "dodge/plan/mpc_qp_solver.hpp"
#include "qp_bench/mpc_like_qp.hpp"

namespace {

constexpr int kN = dodge::plan::kMaxQpVars;  // the MPC's instance (compiled once in core)
constexpr int kM = dodge::plan::kMaxQpRows;
using Solver = dodge::qp::QpSolver<kN, kM>;

using Sequence = dodge::qp::bench::MpcLikeSequence<kN, kM>;

const Sequence& sequence() {
  static const Sequence s = dodge::qp::bench::make_mpc_like_sequence<kN, kM>(1, 30);
  return s;
}

void BM_QpSolve(benchmark::State& state) {
  const bool warm = state.range(0) != 0;
  const Sequence& seq = sequence();
  auto solver = std::make_unique<Solver>();
  size_t i = 0;
  long iterations = 0, active = 0, solves = 0;
  for (auto _ : state) {
    const auto status = solver->solve(*seq.qps[i], warm ? &seq.warm[i] : nullptr);
    benchmark::DoNotOptimize(status);
    iterations += solver->info().iterations;
    active += solver->info().active_bounds + solver->info().active_rows;
    ++solves;
    i = (i + 1) % seq.qps.size();
  }
  state.counters["iterations"] = double(iterations) / double(solves);
  state.counters["active"] = double(active) / double(solves);
}
BENCHMARK(BM_QpSolve)->Arg(0)->Arg(1)->ArgName("warm")->Unit(benchmark::kMicrosecond);

}  // namespace
