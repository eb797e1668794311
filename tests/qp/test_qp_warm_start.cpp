// Warm start: on a closed-loop sequence of slowly changing MPC-shaped QPs, starting from the
// previous (shifted) active set takes fewer iterations than a cold start, and reaches the same
// optimum.
#include <catch2/catch.hpp>

#include "dodge/plan/mpc_qp_solver.hpp"
#include "mpc_like_qp.hpp"
#include "qp_test_instance.hpp"
#include "qp_test_support.hpp"

using namespace dodge::qp;
using dodge::qp::bench::MpcLikeScenario;

namespace {

constexpr int kN = dodge::plan::kMaxQpVars;  // the MPC's instance (compiled once in core)
constexpr int kM = dodge::plan::kMaxQpRows;
using Solver = QpSolver<kN, kM>;
using Data = QpData<kN, kM>;

struct SequenceResult {
  long cold_iterations = 0, warm_iterations = 0;
  int steps = 0, min_active = 1 << 30, max_active = 0;
};

SequenceResult run_sequence(unsigned seed, int steps) {
  auto data = std::make_unique<Data>();
  auto cold = std::make_unique<Solver>();
  auto warm = std::make_unique<Solver>();
  MpcLikeScenario scenario(seed);
  SequenceResult result;
  QpActiveSet<kN, kM> previous;
  for (int step = 0; step < steps; ++step) {
    scenario.build(*data);
    const QpActiveSet<kN, kM> start = dodge::qp::bench::shift_mpc_active_set(previous);
    INFO("seed " << seed << " step " << step);
    REQUIRE(cold->solve(*data) == QpStatus::Solved);
    REQUIRE(warm->solve(*data, step > 0 ? &start : nullptr) == QpStatus::Solved);
    REQUIRE(dodge::qp::test::check_kkt(*data, cold->solution()).worst() <= 1e-8);
    REQUIRE(dodge::qp::test::check_kkt(*data, warm->solution()).worst() <= 1e-8);
    const double f_cold = cold->info().objective, f_warm = warm->info().objective;
    REQUIRE(std::abs(f_cold - f_warm) <= 1e-9 * (1.0 + std::abs(f_cold)));
    if (step > 0) {  // the first step has nothing to warm-start from
      result.cold_iterations += cold->info().iterations;
      result.warm_iterations += warm->info().iterations;
      ++result.steps;
    }
    const int active = cold->info().active_bounds + cold->info().active_rows;
    result.min_active = std::min(result.min_active, active);
    result.max_active = std::max(result.max_active, active);
    previous = warm->solution().active;
    scenario.advance(warm->solution().x.head<4>());
  }
  return result;
}

}  // namespace

TEST_CASE("warm start from the previous active set takes fewer iterations than a cold start",
          "[qp]") {
  const SequenceResult r = run_sequence(1, 20);
  INFO("cold " << r.cold_iterations << " warm " << r.warm_iterations << " over " << r.steps
               << " steps; active " << r.min_active << ".." << r.max_active);
  REQUIRE(r.min_active >= 10);  // the optimum sits on many constraints
  REQUIRE(r.warm_iterations * 2 < r.cold_iterations);
}

TEST_CASE("warm start is never worse than cold start on many MPC-like sequences", "[qp][property]") {
  for (unsigned seed = 2; seed < 8; ++seed) {
    const SequenceResult r = run_sequence(seed, 15);
    INFO("seed " << seed << " cold " << r.cold_iterations << " warm " << r.warm_iterations);
    REQUIRE(r.warm_iterations < r.cold_iterations);
  }
}
