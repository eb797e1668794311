// BM_TrackerUpdate: one Tracker::update with n tracks and n detections (n = 2, 8, 32), people
// walking on a grid in front of the camera with σ = 0.2 m detection noise, 60 Hz frames.
// Budget (issue 4): ≤ 50 µs median for 8 tracks on one core.
// BM_TrackerSelect: select_relevant (K = 2, N = 25) over n confirmed tracks.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "dodge/math/angles.hpp"
#include "dodge/track/tracker.hpp"

namespace {

using namespace dodge;

constexpr double kDt = 1.0 / 60.0;
constexpr int kFrames = 600;  // a 10 s recording, replayed

CameraIntrinsics intrinsics() {
  CameraIntrinsics k;
  k.fx = 424.0 / std::tan(deg_to_rad(43.5));
  k.fy = 240.0 / std::tan(deg_to_rad(29.0));
  k.cx = 423.5;
  k.cy = 239.5;
  return k;
}

// n people 1 m apart on a grid 1.5-4.5 m ahead, each walking ±0.6 m/s back and forth.
std::vector<DetectionList> make_recording(int n) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 0.2);
  std::vector<DetectionList> frames(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    const double t = f * kDt;
    for (int i = 0; i < n; ++i) {
      const int row = i / 8, col = i % 8;
      const double phase = std::sin(0.5 * t + i);
      Detection d;
      d.t_s = t;
      d.p_w = Vec3(1.5 + row, -3.5 + col + 0.5 * phase, 0.85) +
              Vec3(noise(rng), noise(rng), 0.3 * noise(rng));
      d.size_w = Vec3(0.4, 0.5, 1.7);
      d.sigma_p_w = Mat3::Identity() * 0.04;
      d.sigma_s = Mat3::Identity() * 0.0025;
      d.yaw_w = std::atan2(d.p_w.y(), d.p_w.x());
      frames[f].push_back(d);
    }
  }
  return frames;
}

PoseEstimate pose_at(double t) {
  PoseEstimate pose;
  pose.t_s = t;
  pose.p_w = Vec3(0.0, 0.0, 1.0);
  return pose;
}

void BM_TrackerUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<DetectionList> frames = make_recording(n);
  const CameraIntrinsics k = intrinsics();
  Tracker tracker;
  int f = 0;
  double t_offset = 0.0;
  for (int warm = 0; warm < 30; ++warm) tracker.update(frames[warm], pose_at(warm * kDt), k, 848, 480);
  f = 30;
  for (auto _ : state) {
    if (f == kFrames) {  // loop the recording, time keeps increasing
      f = 0;
      t_offset += kFrames * kDt;
    }
    DetectionList dets = frames[f];
    for (Detection& d : dets) d.t_s += t_offset;
    const Status s = tracker.update(dets, pose_at(f * kDt + t_offset), k, 848, 480);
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
  for (int f = 0; f < 60; ++f) tracker.update(frames[f], pose_at(f * kDt), intrinsics(), 848, 480);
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
