// BM_TrackerUpdate: one Tracker::update with n tracks and n detections (n = 2, 8, 32), people
// walking on a grid in front of the camera with σ = 0.2 m detection noise, 60 Hz frames.
// Budget (issue 4): ≤ 50 µs median for 8 tracks on one core.
// BM_TrackerSelect: select_relevant (K = 2, N = 25) over n confirmed tracks.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dodge/track/tracker.hpp"
// The synthetic scene helpers of the tracker tests (core headers only).
#include "../../tests/track/track_sim.hpp"

namespace {

using namespace dodge;
using dodge::test::camera_pose;
using dodge::test::d435_intrinsics;

constexpr double kDt = 1.0 / 60.0;
constexpr int kFrames = 600;  // a 10 s recording, replayed

// n people 1 m apart on a grid 1.5-4.5 m ahead, each walking ±0.5 m back and forth.
std::vector<DetectionList> make_recording(int n) {
  std::mt19937_64 rng(42);
  std::vector<DetectionList> frames(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    const double t = f * kDt;
    for (int i = 0; i < n; ++i) {
      const int row = i / 8, col = i % 8;
      const Vec3 p(1.5 + row, -3.5 + col + 0.5 * std::sin(0.5 * t + i), 0.85);
      frames[f].push_back(dodge::test::make_detection(t, p, Vec3(0.4, 0.5, 1.7), camera_pose(t),
                                                      0.2, 0.05, rng));
    }
  }
  return frames;
}

void BM_TrackerUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<DetectionList> frames = make_recording(n);
  const CameraIntrinsics k = d435_intrinsics();
  Tracker tracker;
  int f = 0;
  double t_offset = 0.0;
  for (int warm = 0; warm < 30; ++warm) tracker.update(frames[warm], camera_pose(warm * kDt), k, 848, 480);
  f = 30;
  for (auto _ : state) {
    if (f == kFrames) {  // loop the recording, time keeps increasing
      f = 0;
      t_offset += kFrames * kDt;
    }
    DetectionList dets = frames[f];
    for (Detection& d : dets) d.t_s += t_offset;
    const Status s = tracker.update(dets, camera_pose(f * kDt + t_offset), k, 848, 480);
    benchmark::DoNotOptimize(s);
    ++f;
  }
  state.counters["tracks"] = tracker.tracks().size();
}
BENCHMARK(BM_TrackerUpdate)->Arg(2)->Arg(8)->Arg(32)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_TrackerSelect(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<DetectionList> frames = make_recording(n);
  Tracker tracker;
  for (int f = 0; f < 60; ++f) tracker.update(frames[f], camera_pose(f * kDt), d435_intrinsics(), 848, 480);
  PredictedObstacleList out;
  const double t = 59 * kDt + 0.01;
  for (auto _ : state) {
    const Status s = tracker.select_relevant(t, 25, 0.06, Vec3(0.0, 0.0, 1.0), out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
  state.counters["selected"] = out.size();
}
BENCHMARK(BM_TrackerSelect)->Arg(2)->Arg(8)->Arg(32);

}  // namespace
