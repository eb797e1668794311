// BM_StaticMapUpdate: one StaticMap::update() per 848 x 480 D435 frame (noise on) of the
// `furniture` room (harness/scenarios/furniture.yaml: its walls, two tables, a shelf, a wide
// cabinet and a person), the camera flying the straight path toward the cabinet with a small
// roll and pitch wobble (the pose noise of a recording), so the map's insert and clear steps
// see structures in most columns. The detector runs untimed before each update; the map is
// reset (untimed) when the sequence starts over, so every pass maps the same frames; the
// counters are the first pass's means per frame (structure points inserted, occupied cells).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "dodge/detect/u_depth_detector.hpp"
#include "dodge/map/static_map.hpp"
#include "dodge/math/rotation.hpp"
#include "sim/depth_renderer.hpp"

namespace {

using namespace dodge;

constexpr int kFrames = 40;
constexpr double kFramePeriodS = 1.0 / 60.0;

struct MapFrames {
  CameraIntrinsics intrinsics{430.0, 430.0, 424.0, 240.0};
  std::vector<std::vector<std::uint16_t>> depth_mm;  // 848 x 480 each
  std::vector<PoseEstimate> poses;
};

sim::Scene furniture_room() {
  sim::Scene scene;
  scene.add_room(-1.0, 9.0, -4.0, 4.0, 3.0);
  const double deg = M_PI / 180.0;
  scene.add_box(Vec3(2.2, 0.3, 0.375), Vec3(1.6, 0.8, 0.75), 20.0 * deg);  // table under the path
  scene.add_box(Vec3(5.0, -2.5, 0.375), Vec3(1.6, 0.8, 0.75));             // table to the right
  scene.add_box(Vec3(4.0, 2.2, 1.0), Vec3(0.4, 2.0, 2.0), 30.0 * deg);     // shelf to the left
  scene.add_box(Vec3(6.0, 0.5, 0.5), Vec3(0.6, 2.0, 1.0));                 // cabinet across
  scene.add_person(3.6, -1.0);
  return scene;
}

const MapFrames& frames() {
  static const MapFrames recorded = [] {
    MapFrames f;
    const sim::Scene scene = furniture_room();
    sim::DepthNoise noise;
    noise.enabled = true;
    std::mt19937_64 rng(1001);
    sim::DepthImage image(848, 480);
    for (int i = 0; i < kFrames; ++i) {
      PoseEstimate pose;
      pose.t_s = i * kFramePeriodS;
      // 0.1 m a frame from the start toward the cabinet, yaw, roll and pitch within a few degrees.
      pose.p_w = Vec3(0.1 * i, 0.1 * std::sin(0.3 * i), 1.2 + 0.05 * std::sin(0.5 * i));
      pose.q_wb = quaternion_from_euler(
          EulerZyx{0.03 * std::sin(0.7 * i), 0.04 * std::sin(0.4 * i), 0.15 * std::sin(0.2 * i)});
      pose.sigma_p_w = Mat3::Identity() * 1e-4;
      sim::render(scene, f.intrinsics, pose, noise, rng, image);
      f.depth_mm.emplace_back(image.data(), image.data() + 848 * 480);
      f.poses.push_back(pose);
    }
    return f;
  }();
  return recorded;
}

void BM_StaticMapUpdate(benchmark::State& state) {
  const MapFrames& f = frames();
  auto detector = std::make_unique<UDepthDetector>();
  auto map = std::make_unique<StaticMap>();
  DetectionList detections;
  const TrackList tracks;
  int i = 0;
  long structure_points = 0, cells = 0, updates = 0;
  for (auto _ : state) {
    state.PauseTiming();
    if (i == kFrames) {
      i = 0;
      map->reset();
    }
    const DepthImageView view{f.depth_mm[static_cast<std::size_t>(i)].data(), 848, 480, 848,
                              f.poses[i].t_s};
    detector->detect(view, f.intrinsics, f.poses[i], detections);
    state.ResumeTiming();
    const Status st = map->update(view, f.intrinsics, detector->u_map(), detector->depth_bins(),
                                  detections, tracks, f.poses[i]);
    benchmark::DoNotOptimize(st);
    benchmark::ClobberMemory();
    if (updates < kFrames) {  // the first pass: the same sums however many passes ran
      structure_points += map->info().num_structure_points;
      cells += map->info().num_cells;
    }
    ++updates;
    ++i;
  }
  const long counted = updates < kFrames ? updates : kFrames;
  if (counted > 0) {
    state.counters["structure_points"] = static_cast<double>(structure_points) / counted;
    state.counters["cells"] = static_cast<double>(cells) / counted;
  }
}

BENCHMARK(BM_StaticMapUpdate)->Unit(benchmark::kMicrosecond);

}  // namespace
