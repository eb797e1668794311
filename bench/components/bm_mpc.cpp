// BM_MpcStep (preparation + feedback) and BM_MpcFeedback (feedback alone) with 0, 2 and 8
// obstacles, replaying the inputs of an avoidance manoeuvre so the active set changes from step
// to step (issue 6); BM_MpcStepStatic with 2 walkers and 6 static boxes (walls along the path,
// a cabinet and a pillar in it: static_constraint.hpp's faces, issue 18). Each benchmark replays the recorded sequence from a reset MPC, times every
// step (manual time) and reports the median, p99 and max per step and the mean QP iterations.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/discretization.hpp"
#include "dodge/static_obstacle.hpp"

namespace {

using namespace dodge;
using namespace dodge::plan;

struct Recording {
  Goal goal;
  std::vector<MavState> states;
  std::vector<PredictedObstacleList> obstacles;
  StaticBoxList statics;  // the same every step
};

StaticBox box(const Vec3& min_w, const Vec3& max_w, int id) {
  StaticBox b;
  b.min_w = min_w;
  b.max_w = max_w;
  b.id = id;
  return b;
}

// A 4.4 m wide corridor along the path in two segments per side, a cabinet on the left at 3 m
// and a pillar on the right at 6 m.
StaticBoxList corridor_boxes() {
  StaticBoxList boxes;
  boxes.push_back(box(Vec3(3.0, 1.2, 0.0), Vec3(3.6, 2.0, 1.2), 0));
  boxes.push_back(box(Vec3(6.0, -2.2, 0.0), Vec3(6.4, -1.6, 3.0), 1));
  boxes.push_back(box(Vec3(-1.0, 2.0, 0.0), Vec3(4.0, 2.2, 3.0), 2));
  boxes.push_back(box(Vec3(4.0, 2.0, 0.0), Vec3(10.0, 2.2, 3.0), 3));
  boxes.push_back(box(Vec3(-1.0, -2.4, 0.0), Vec3(4.0, -2.2, 3.0), 4));
  boxes.push_back(box(Vec3(4.0, -2.4, 0.0), Vec3(10.0, -2.2, 3.0), 5));
  return boxes;
}

PredictedObstacle walker(int id, const Vec3& p, const Vec3& v, int n, double dt) {
  PredictedObstacle o;
  o.id = id;
  o.semi_axes = Vec3(0.35, 0.35, 1.47);
  o.v_w = v;
  o.num_stages = n;
  o.dt_s = dt;
  for (int k = 0; k <= n; ++k) {
    o.p_w[k] = p + v * (k * dt);
    const double s = 0.05 + 0.005 * k;
    o.sigma_p_w[k] = Mat3::Identity() * (s * s);
  }
  return o;
}

// Flies 8 m ahead past `count` walkers crossing the path (the first two cross at 1.2 m/s and
// head-on; more are spread along the path) and records each step's inputs. The plant is the
// model integrated at 1 kHz.
Recording record(int count, bool statics) {
  const MpcParams params;
  auto mpc = std::make_unique<CcMpc>(params);
  Recording rec;
  if (statics) rec.statics = corridor_boxes();
  rec.goal.p_w = Vec3(8.0, 0.0, 1.5);
  const Vec3 p0[8] = {Vec3(4.0, -4.0, 0.85), Vec3(9.0, 0.1, 0.85), Vec3(2.5, 3.0, 0.85),
                      Vec3(6.0, -2.5, 0.85), Vec3(5.0, 2.0, 0.85),  Vec3(7.0, 3.5, 0.85),
                      Vec3(3.0, -3.0, 0.85), Vec3(10.0, -1.0, 0.85)};
  const Vec3 v0[8] = {Vec3(0.0, 1.2, 0.0),  Vec3(-1.2, 0.0, 0.0), Vec3(0.0, -1.0, 0.0),
                      Vec3(0.0, 0.8, 0.0),  Vec3(0.3, -0.9, 0.0), Vec3(-0.2, -1.1, 0.0),
                      Vec3(0.2, 1.0, 0.0),  Vec3(-1.0, 0.2, 0.0)};
  MavState s;
  s.x.setZero();
  s.x[kPz] = 1.5;
  for (int i = 0; i < 150; ++i) {
    const double t = i * params.dt_s;
    s.t_s = t;
    PredictedObstacleList obs;
    for (int w = 0; w < count; ++w)
      obs.push_back(walker(w, p0[w] + v0[w] * t, v0[w], params.num_stages, params.dt_s));
    rec.states.push_back(s);
    rec.obstacles.push_back(obs);
    InputVector u;
    mpc->step(s, rec.goal, obs, rec.statics, &u);
    s.x = rk4_step(s.x, u, params.dt_s, 60, params.model);
  }
  return rec;
}

const Recording& recording(int count, bool statics) {
  static const Recording r0 = record(0, false), r2 = record(2, false), r8 = record(8, false),
                         r2s = record(2, true);
  if (statics) return r2s;
  return count == 0 ? r0 : count == 2 ? r2 : r8;
}

void report(benchmark::State& state, std::vector<double>& us, double qp_iterations,
            double static_faces, long steps) {
  std::sort(us.begin(), us.end());
  if (us.empty()) return;
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * us.size()))];
  state.counters["max_us"] = us.back();
  state.counters["qp_iter_mean"] = qp_iterations / static_cast<double>(steps);
  if (static_faces > 0.0) state.counters["static_faces_mean"] = static_faces / static_cast<double>(steps);
}

template <bool kFeedbackOnly, bool kStatics = false>
void run(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const Recording& rec = recording(count, kStatics);
  auto mpc = std::make_unique<CcMpc>(MpcParams{});
  std::vector<double> us;
  us.reserve(1 << 16);
  double qp_iterations = 0.0, static_faces = 0.0;
  long steps = 0;
  std::size_t i = 0;
  InputVector u;
  for (auto _ : state) {
    if (i == rec.states.size()) {
      i = 0;
      mpc->reset();
    }
    const auto start = std::chrono::steady_clock::now();
    if (kFeedbackOnly) {
      mpc->prepare(rec.states[i], rec.goal, rec.obstacles[i], rec.statics);
      const auto fb = std::chrono::steady_clock::now();
      mpc->feedback(rec.states[i], &u);
      const auto end = std::chrono::steady_clock::now();
      const double s = std::chrono::duration<double>(end - fb).count();
      state.SetIterationTime(s);
      us.push_back(1e6 * s);
      (void)start;
    } else {
      mpc->step(rec.states[i], rec.goal, rec.obstacles[i], rec.statics, &u);
      const auto end = std::chrono::steady_clock::now();
      const double s = std::chrono::duration<double>(end - start).count();
      state.SetIterationTime(s);
      us.push_back(1e6 * s);
    }
    benchmark::DoNotOptimize(u);
    qp_iterations += mpc->info().qp_iterations;
    static_faces += mpc->info().num_static_faces;
    ++steps;
    ++i;
  }
  report(state, us, qp_iterations, static_faces, steps);
}

void BM_MpcStep(benchmark::State& state) { run<false>(state); }
void BM_MpcFeedback(benchmark::State& state) { run<true>(state); }
void BM_MpcStepStatic(benchmark::State& state) { run<false, true>(state); }

BENCHMARK(BM_MpcStep)->Arg(0)->Arg(2)->Arg(8)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcFeedback)->Arg(0)->Arg(2)->Arg(8)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcStepStatic)->Arg(2)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
