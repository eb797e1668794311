// dodge-icount-qp: the QP solver on the MPC-shaped QP sequence of BM_QpSolve
// (bench/qp_bench/mpc_like_qp.hpp: n = 107, m = 400, 30 closed-loop steps), each QP solved cold
// and then warm-started from the previous step's shifted active set, with callgrind client
// requests around each solve: run under `valgrind --tool=callgrind --collect-atstart=no`, every
// solve is one dump ("qp_cold" or "qp_warm"), building the QPs is not counted. Natively the
// requests do nothing and the program only checks that every solve succeeds.
#include <cstdio>
#include <memory>

#include <valgrind/callgrind.h>

#include "dodge/plan/mpc_qp_solver.hpp"
#include "qp_bench/mpc_like_qp.hpp"

namespace {

using Solver = dodge::qp::QpSolver<dodge::plan::kMaxQpVars, dodge::plan::kMaxQpRows>;  // the MPC's instance
using Data = dodge::qp::QpData<dodge::plan::kMaxQpVars, dodge::plan::kMaxQpRows>;
using ActiveSet = dodge::qp::QpActiveSet<dodge::plan::kMaxQpVars, dodge::plan::kMaxQpRows>;

bool measured_solve(Solver& solver, const Data& d, const ActiveSet* warm, const char* name) {
  CALLGRIND_TOGGLE_COLLECT;
  const dodge::qp::QpStatus status = solver.solve(d, warm);
  CALLGRIND_TOGGLE_COLLECT;
  CALLGRIND_DUMP_STATS_AT(name);
  return status == dodge::qp::QpStatus::Solved;
}

}  // namespace

int main() {
  constexpr int kSteps = 30;
  dodge::qp::bench::MpcLikeScenario scenario(1);
  auto solver = std::make_unique<Solver>();
  auto d = std::make_unique<Data>();
  ActiveSet previous;
  for (int step = 0; step <= kSteps; ++step) {
    scenario.build(*d);
    // Step 0 has no previous active set: it only starts the sequence, as in BM_QpSolve.
    if (step > 0) {
      const ActiveSet warm = dodge::qp::bench::shift_mpc_active_set(previous);
      if (!measured_solve(*solver, *d, nullptr, "qp_cold") ||
          !measured_solve(*solver, *d, &warm, "qp_warm")) {
        std::fprintf(stderr, "dodge-icount-qp: step %d: the QP was not solved\n", step);
        return 1;
      }
    } else if (solver->solve(*d) != dodge::qp::QpStatus::Solved) {
      std::fprintf(stderr, "dodge-icount-qp: step 0: the QP was not solved\n");
      return 1;
    }
    previous = solver->solution().active;
    scenario.advance(solver->solution().x.head<4>());
  }
  std::printf("dodge-icount-qp: %d QPs solved cold and warm\n", kSteps);
  return 0;
}
