// BM_PipelineFrame: one depth frame through the pipeline (detector + tracker) followed by one
// MPC step (on_control), a 848 x 480 D435 frame with two people walking in view while the MAV
// flies toward a goal 8 m ahead. The recorded flight is replayed from a reset pipeline.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "dodge/math/rotation.hpp"
#include "dodge/pipeline/pipeline.hpp"
#include "dodge/plan/discretization.hpp"

namespace {

using namespace dodge;

struct Frame {
  std::vector<std::uint16_t> pixels;
  PoseEstimate pose;
  MavState state;
};

// Level camera at the MAV's position and yaw; people as constant-depth rectangles.
std::vector<std::uint16_t> render(const PipelineParams& p, const StateVector& x,
                                  const Vec3* people, int count) {
  std::vector<std::uint16_t> img(static_cast<std::size_t>(p.camera.width) * p.camera.height, 0);
  const CameraIntrinsics k = p.camera.intrinsics();
  const double c = std::cos(x[kPsi]), s = std::sin(x[kPsi]);
  for (int i = 0; i < count; ++i) {
    const Vec3 d = people[i] - x.segment<3>(kPx);
    const double depth = c * d.x() + s * d.y() - 0.2;
    if (depth < 0.3) continue;
    const double lat = -s * d.x() + c * d.y();
    auto cl = [](int v, int hi) { return v < 0 ? 0 : (v > hi ? hi : v); };
    const int u0 = cl(static_cast<int>(k.cx - k.fx * (lat + 0.25) / depth), p.camera.width);
    const int u1 = cl(static_cast<int>(k.cx - k.fx * (lat - 0.25) / depth), p.camera.width);
    const int v0 = cl(static_cast<int>(k.cy - k.fy * (d.z() + 0.85) / depth), p.camera.height);
    const int v1 = cl(static_cast<int>(k.cy - k.fy * (d.z() - 0.85) / depth), p.camera.height);
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u)
        img[static_cast<std::size_t>(v) * p.camera.width + u] =
            static_cast<std::uint16_t>(depth * 1000.0);
  }
  return img;
}

const std::vector<Frame>& recording() {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> out;
    const PipelineParams params;
    auto pipeline = std::make_unique<Pipeline>(params);
    Goal goal;
    goal.p_w = Vec3(8.0, 0.0, 1.5);
    StateVector x = StateVector::Zero();
    x[kPz] = 1.5;
    InputVector u = InputVector::Zero();
    for (int i = 0; i < 120; ++i) {
      const double t = i * params.mpc.dt_s;
      const Vec3 people[2] = {Vec3(4.0, -2.0 + 1.0 * t, 0.85), Vec3(6.0, 1.5 - 0.8 * t, 0.85)};
      Frame f;
      f.pixels = render(params, x, people, 2);
      f.pose.t_s = t;
      f.pose.p_w = x.segment<3>(kPx);
      f.pose.q_wb = quaternion_from_euler(EulerZyx{0.0, 0.0, x[kPsi]});
      f.state.t_s = t;
      f.state.x = x;
      DepthImageView view{f.pixels.data(), params.camera.width, params.camera.height,
                          params.camera.width, t};
      pipeline->on_depth(view, f.pose);
      pipeline->on_control(t, f.state, goal, &u);
      x = plan::rk4_step(x, u, params.mpc.dt_s, 60, params.mpc.model);
      out.push_back(std::move(f));
    }
    return out;
  }();
  return frames;
}

void BM_PipelineFrame(benchmark::State& state) {
  const std::vector<Frame>& frames = recording();
  const PipelineParams params;
  auto pipeline = std::make_unique<Pipeline>(params);
  Goal goal;
  goal.p_w = Vec3(8.0, 0.0, 1.5);
  std::size_t i = 0;
  InputVector u;
  for (auto _ : state) {
    if (i == frames.size()) {
      state.PauseTiming();
      pipeline->reset();
      i = 0;
      state.ResumeTiming();
    }
    const Frame& f = frames[i];
    DepthImageView view{f.pixels.data(), params.camera.width, params.camera.height,
                        params.camera.width, f.pose.t_s};
    pipeline->on_depth(view, f.pose);
    pipeline->on_control(f.state.t_s, f.state, goal, &u);
    benchmark::DoNotOptimize(u);
    ++i;
  }
}
BENCHMARK(BM_PipelineFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
