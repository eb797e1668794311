// BM_MpcStep (preparation + feedback) and BM_MpcFeedback (feedback alone) with 0, 2 and 8
// obstacles, replaying the inputs of an avoidance manoeuvre so the active set changes from step
// to step (issue 6); with 2 walkers and 6 static boxes (static_constraint.hpp's faces, issue 18),
// BM_MpcStepStatic in a corridor (walls along the path, a cabinet and a pillar in it) and
// BM_MpcStepRoom/2/W in a room (a wall across it with a door W cm wide to pass: two wall
// segments, the door's two jambs, the lintel, and a table under the path). Each benchmark
// replays the recorded sequence from a reset MPC, times every step (manual time) and reports
// the median, p99 and max per step and the mean QP iterations; the static ones also the mean
// faces per step, the steps that fell back, the recorded flight's closest approach to a box and
// whether it reached the goal.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/discretization.hpp"
#include "dodge/plan/static_constraint.hpp"
#include "dodge/static_obstacle.hpp"

namespace {

using namespace dodge;
using namespace dodge::plan;

// The static boxes of a recording.
enum class Statics { kNone, kCorridor, kRoom };

struct Recording {
  MpcParams params;
  Goal goal;
  std::vector<MavState> states;
  std::vector<PredictedObstacleList> obstacles;
  StaticBoxList statics;  // the same every step
  // Over the flown states: the smallest distance from the MAV's centre to a box (+inf without
  // boxes), to be read against the MAV radius (MpcParams::mav_radius_m).
  double closest_box_m = std::numeric_limits<double>::infinity();
  bool goal_reached = false;  // within kGoalToleranceM of the goal at some step
};

// dodge-sim's goal tolerance: its runs stop there, and so does the room's recording.
constexpr double kGoalToleranceM = 0.3;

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

// An 8 m wide room (y = -4 .. 4) with a wall across it at x = 4 m, floor to ceiling (3 m), and
// a door door_m wide and 2.1 m high whose middle is at y = 1 m, 1 m left of the start: the
// wall's two segments, the door frame's jambs (10 cm wide, 5 cm proud of the wall on each
// side), the lintel over the door, and a 0.75 m table partly under the path before the wall.
StaticBoxList room_boxes(double door_m) {
  const double right = 1.0 - 0.5 * door_m, left = 1.0 + 0.5 * door_m;  // the door's sides, y
  StaticBoxList boxes;
  boxes.push_back(box(Vec3(4.0, -4.0, 0.0), Vec3(4.2, right - 0.1, 3.0), 0));   // wall, right
  boxes.push_back(box(Vec3(3.95, right - 0.1, 0.0), Vec3(4.25, right, 2.1), 1));  // right jamb
  boxes.push_back(box(Vec3(3.95, left, 0.0), Vec3(4.25, left + 0.1, 2.1), 2));    // left jamb
  boxes.push_back(box(Vec3(4.0, left + 0.1, 0.0), Vec3(4.2, 4.0, 3.0), 3));     // wall, left
  boxes.push_back(box(Vec3(4.0, right - 0.1, 2.1), Vec3(4.2, left + 0.1, 3.0), 4));  // lintel
  boxes.push_back(box(Vec3(1.4, -0.6, 0.0), Vec3(3.0, 0.2, 0.75), 5));           // table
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
// head-on; more are spread along the path) and records each step's inputs, 150 steps (9 s). In
// the room (door door_m wide) the MAV flies at 1.2 m, as dodge-sim's scenarios do, to the goal
// beyond the door in line with it, (8, 1, 1.2), inside a geofence on the room's side walls as
// a pilot would set it (the MAV's centre within y = -3.6 .. 3.6: else it flies round the wall's
// end); the two walkers cross the room on either side of the wall; the recording stops at the
// goal. The plant is the model integrated at 1 kHz.
Recording record(int count, Statics statics, double door_m = 0.0) {
  Recording rec;
  if (statics == Statics::kRoom) {
    rec.params.workspace.min_w.y() = -3.6;
    rec.params.workspace.max_w.y() = 3.6;
  }
  const MpcParams& params = rec.params;
  auto mpc = std::make_unique<CcMpc>(params);
  if (statics == Statics::kCorridor) rec.statics = corridor_boxes();
  if (statics == Statics::kRoom) rec.statics = room_boxes(door_m);
  const double z = statics == Statics::kRoom ? 1.2 : 1.5;
  rec.goal.p_w = statics == Statics::kRoom ? Vec3(8.0, 1.0, z) : Vec3(8.0, 0.0, z);
  Vec3 p0[8] = {Vec3(4.0, -4.0, 0.85), Vec3(9.0, 0.1, 0.85), Vec3(2.5, 3.0, 0.85),
                Vec3(6.0, -2.5, 0.85), Vec3(5.0, 2.0, 0.85),  Vec3(7.0, 3.5, 0.85),
                Vec3(3.0, -3.0, 0.85), Vec3(10.0, -1.0, 0.85)};
  Vec3 v0[8] = {Vec3(0.0, 1.2, 0.0),  Vec3(-1.2, 0.0, 0.0), Vec3(0.0, -1.0, 0.0),
                Vec3(0.0, 0.8, 0.0),  Vec3(0.3, -0.9, 0.0), Vec3(-0.2, -1.1, 0.0),
                Vec3(0.2, 1.0, 0.0),  Vec3(-1.0, 0.2, 0.0)};
  if (statics == Statics::kRoom) {
    // Not through the wall: one crosses before it (beyond the table), one after it.
    p0[0] = Vec3(3.4, -3.5, 0.85);
    v0[0] = Vec3(0.0, 1.0, 0.0);
    p0[1] = Vec3(6.0, 3.5, 0.85);
    v0[1] = Vec3(0.0, -1.0, 0.0);
  }
  MavState s;
  s.x.setZero();
  s.x[kPz] = z;
  const bool stop_at_goal = statics == Statics::kRoom;
  for (int i = 0; i < 150 && !(stop_at_goal && rec.goal_reached); ++i) {
    const double t = i * params.dt_s;
    s.t_s = t;
    PredictedObstacleList obs;
    for (int w = 0; w < count; ++w)
      obs.push_back(walker(w, p0[w] + v0[w] * t, v0[w], params.num_stages, params.dt_s));
    rec.states.push_back(s);
    rec.obstacles.push_back(obs);
    const Vec3 p_w(s.x[kPx], s.x[kPy], s.x[kPz]);
    for (const StaticBox& b : rec.statics)
      rec.closest_box_m = std::min(rec.closest_box_m, box_closest_point(b, p_w).distance_m);
    InputVector u;
    mpc->step(s, rec.goal, obs, rec.statics, &u);
    s.x = rk4_step(s.x, u, params.dt_s, 60, params.model);
    const Vec3 to_goal = Vec3(s.x[kPx], s.x[kPy], s.x[kPz]) - rec.goal.p_w;
    rec.goal_reached = rec.goal_reached || to_goal.norm() <= kGoalToleranceM;
  }
  return rec;
}

// The recordings the benchmarks' arguments name (count: 0, 2, 8 walkers; 2 with statics; the
// room's door 120 or 140 cm).
const Recording& recording(int count, Statics statics, int door_cm) {
  static const Recording r0 = record(0, Statics::kNone), r2 = record(2, Statics::kNone),
                         r8 = record(8, Statics::kNone), r2c = record(2, Statics::kCorridor),
                         r2d120 = record(2, Statics::kRoom, 1.2),
                         r2d140 = record(2, Statics::kRoom, 1.4);
  if (statics == Statics::kCorridor) return r2c;
  if (statics == Statics::kRoom) return door_cm == 120 ? r2d120 : r2d140;
  return count == 0 ? r0 : count == 2 ? r2 : r8;
}

struct StepTotals {
  double qp_iterations = 0.0, static_faces = 0.0;
  long steps = 0, fallbacks = 0;
};

void report(benchmark::State& state, std::vector<double>& us, const StepTotals& totals,
            const Recording& rec) {
  std::sort(us.begin(), us.end());
  if (us.empty()) return;
  const double steps = static_cast<double>(totals.steps);
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * us.size()))];
  state.counters["max_us"] = us.back();
  state.counters["qp_iter_mean"] = totals.qp_iterations / steps;
  if (rec.statics.empty()) return;
  state.counters["static_faces_mean"] = totals.static_faces / steps;
  state.counters["fallback_steps_pct"] = 100.0 * static_cast<double>(totals.fallbacks) / steps;
  state.counters["closest_box_m"] = rec.closest_box_m;
  state.counters["steps_recorded"] = static_cast<double>(rec.states.size());
  state.counters["goal_reached"] = rec.goal_reached ? 1.0 : 0.0;
}

template <bool kFeedbackOnly, Statics kStatics = Statics::kNone>
void run(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const int door_cm = kStatics == Statics::kRoom ? static_cast<int>(state.range(1)) : 0;
  const Recording& rec = recording(count, kStatics, door_cm);
  auto mpc = std::make_unique<CcMpc>(rec.params);
  std::vector<double> us;
  us.reserve(1 << 16);
  StepTotals totals;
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
    totals.qp_iterations += mpc->info().qp_iterations;
    totals.static_faces += mpc->info().num_static_faces;
    totals.fallbacks += mpc->info().fallback ? 1 : 0;
    ++totals.steps;
    ++i;
  }
  report(state, us, totals, rec);
}

void BM_MpcStep(benchmark::State& state) { run<false>(state); }
void BM_MpcFeedback(benchmark::State& state) { run<true>(state); }
void BM_MpcStepStatic(benchmark::State& state) { run<false, Statics::kCorridor>(state); }
void BM_MpcStepRoom(benchmark::State& state) { run<false, Statics::kRoom>(state); }

BENCHMARK(BM_MpcStep)->Arg(0)->Arg(2)->Arg(8)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcFeedback)->Arg(0)->Arg(2)->Arg(8)->UseManualTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcStepStatic)->Arg(2)->UseManualTime()->Unit(benchmark::kMicrosecond);
// 140 cm: the MAV flies through the door; 120 cm (the doorway scenario's): it stops in front of
// it (the faces' chance term leaves the 0.8 m MAV too little room), so every step has the door's
// faces.
BENCHMARK(BM_MpcStepRoom)->Args({2, 140})->Args({2, 120})->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
