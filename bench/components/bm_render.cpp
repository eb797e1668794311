// BM_Render: one sim::render() of the D435 frame the simulator renders (848x480, f = 430) of a
// lab room (floor, ceiling, four walls) with 0, 2 or 6 people at 1.5-4.5 m, noise off or on.
// The closed loop renders 60 such frames per simulated second, so this bounds dodge-sim's
// real-time factor (issue 7: >= 10x on one core for Scenario 1).
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "sim/depth_renderer.hpp"

namespace {

using namespace dodge;

void BM_Render(benchmark::State& state) {
  const int people = static_cast<int>(state.range(0));
  const bool noisy = state.range(1) != 0;
  const CameraIntrinsics k{430.0, 430.0, 424.0, 240.0};
  PoseEstimate pose;
  pose.p_w = Vec3(0.0, 0.0, 1.2);
  sim::Scene scene;
  scene.add_room(-2.0, 6.5, -3.5, 3.5, 3.0);
  const double ranges[] = {2.0, 3.5, 1.5, 4.5, 2.8, 4.0};
  const double bearings[] = {0.25, -0.3, -0.55, 0.5, 0.0, -0.05};
  for (int i = 0; i < people; ++i)
    scene.add_person(ranges[i] * std::cos(bearings[i]), ranges[i] * std::sin(bearings[i]));
  sim::DepthImage image(848, 480);
  sim::DepthNoise noise;
  noise.enabled = noisy;
  std::mt19937_64 rng(2024);
  for (auto _ : state) {
    sim::render(scene, k, pose, noise, rng, image);
    benchmark::DoNotOptimize(image.data());
    benchmark::ClobberMemory();
  }
}

BENCHMARK(BM_Render)
    ->ArgNames({"people", "noise"})
    ->ArgsProduct({{0, 2, 6}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
