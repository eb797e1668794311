// BM_Detect: one UDepthDetector::detect() on a rendered D435 frame (noise on) of a room with
// floor, ceiling and walls and 0, 2 or 6 people at 1.5-4.5 m. Budget (issue 3): median
// <= 1.0 ms per 848x480 frame with 2 people, Release, one core.
// BM_UDepthMapBuild: the U-depth histogram alone (UDepthMap::build, with the ground filter of
// the pose, level or rolled 5 degrees), the detector's per-pixel pass.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>

#include "dodge/detect/u_depth_detector.hpp"
#include "dodge/detect/u_depth_map.hpp"
#include "dodge/math/rotation.hpp"
#include "sim/depth_renderer.hpp"

namespace {

using namespace dodge;

struct BenchFrame {
  sim::DepthImage image;
  CameraIntrinsics intrinsics;
  PoseEstimate pose;
};

std::unique_ptr<BenchFrame> make_frame(int width, int people, double roll_rad = 0.0) {
  auto f = std::make_unique<BenchFrame>();
  f->intrinsics = width == 848 ? CameraIntrinsics{430.0, 430.0, 424.0, 240.0}
                               : CameraIntrinsics{385.0, 385.0, 320.0, 240.0};
  f->pose.p_w = Vec3(0.0, 0.0, 1.2);
  f->pose.q_wb = quaternion_from_euler(EulerZyx{roll_rad, 0.0, 0.0});
  sim::Scene scene;
  scene.add_room(-2.0, 6.5, -3.5, 3.5, 3.0);  // side walls in range at wide bearings
  const double ranges[] = {2.0, 3.5, 1.5, 4.5, 2.8, 4.0};
  const double bearings[] = {0.25, -0.3, -0.55, 0.5, 0.0, -0.05};
  for (int i = 0; i < people; ++i)
    scene.add_person(ranges[i] * std::cos(bearings[i]), ranges[i] * std::sin(bearings[i]));
  f->image.resize(width, 480);
  sim::DepthNoise noise;
  noise.enabled = true;
  std::mt19937_64 rng(2024);
  sim::render(scene, f->intrinsics, f->pose, noise, rng, f->image);
  return f;
}

void BM_Detect(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int people = static_cast<int>(state.range(1));
  const auto frame = make_frame(width, people);
  auto detector = std::make_unique<UDepthDetector>();
  DetectionList out;
  const DepthImageView view = frame->image.view();
  for (auto _ : state) {
    detector->detect(view, frame->intrinsics, frame->pose, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["detections"] = out.size();
  state.counters["obstacles"] = [&] {
    int n = 0;
    for (const Detection& d : out) n += d.structure ? 0 : 1;
    return n;
  }();
}

BENCHMARK(BM_Detect)
    ->ArgNames({"width", "people"})
    ->ArgsProduct({{640, 848}, {0, 2, 6}})
    ->Unit(benchmark::kMicrosecond);

void BM_UDepthMapBuild(benchmark::State& state) {
  const double roll_rad = state.range(1) * 3.14159265358979323846 / 180.0;
  const auto frame = make_frame(848, static_cast<int>(state.range(0)), roll_rad);
  const DetectorParams params;
  auto bins = std::make_unique<DepthBins>();
  if (!ok(bins->configure(params))) {
    state.SkipWithError("depth bins");
    return;
  }
  auto ground = std::make_unique<GroundFilter>();
  ground->configure(frame->pose, frame->intrinsics, 848, 480, params);
  auto map = std::make_unique<UDepthMap>();
  const DepthImageView view = frame->image.view();
  for (auto _ : state) {
    map->build(view, *bins, *ground, params, frame->intrinsics.fx);
    benchmark::DoNotOptimize(map->poi_cells());
    benchmark::ClobberMemory();
  }
  state.counters["poi_cells"] = map->poi_cells();
  state.counters["in_range"] = map->pixels_in_range();
}

BENCHMARK(BM_UDepthMapBuild)
    ->ArgNames({"people", "roll_deg"})
    ->ArgsProduct({{2}, {0, 5}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
