// PipelinePlanner's map_stats(): the static map's cells and the MPC's static boxes and faces as
// the status line of dodge-onboard reads them, on the dry run's scene (a wall at 4 m with a box
// 2 m ahead, make_test_sequence.cpp) at 64 x 48 pixels.
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include "executive/pipeline_planner.hpp"

using namespace dodge;
using namespace dodge::onboard;

namespace {

constexpr int kWidth = 64, kHeight = 48;
const CameraIntrinsics kIntrinsics{32.0 / 0.9490, 24.0 / 0.5543, 31.5, 23.5};

PipelineParams small_camera() {
  PipelineParams p;
  p.camera.set_intrinsics(kIntrinsics);
  p.camera.width = kWidth;
  p.camera.height = kHeight;
  return p;
}

// Frame k of the scene, the camera 1 m high moving forward at 0.5 m/s.
void feed_frame(PipelinePlanner& planner, int k, const CameraIntrinsics& intrinsics,
                std::vector<std::uint16_t>& mm) {
  const double t = k / 60.0, x = 0.5 * t;
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const bool box = u >= 24 && u < 40 && v >= 12 && v < 40;
      mm[v * kWidth + u] = static_cast<std::uint16_t>(1000.0 * ((box ? 2.0 : 4.0) - x));
    }
  const DepthImageView view{mm.data(), kWidth, kHeight, kWidth, t};
  PoseEstimate pose;
  pose.t_s = t;
  pose.p_w = Vec3(x, 0.0, 1.0);
  planner.on_depth(view, intrinsics, pose);
}

}  // namespace

TEST_CASE("map_stats reports the static map's cells and the MPC's static boxes and faces",
          "[pipeline_planner]") {
  PipelinePlanner planner(small_camera());
  REQUIRE(planner.init_status() == Status::Ok);
  CHECK(planner.map_stats().cells == 0);
  CHECK(planner.map_stats().boxes == 0);
  CHECK(planner.map_stats().faces == 0);
  std::vector<std::uint16_t> mm(kWidth * kHeight);
  for (int k = 0; k < 30; ++k) feed_frame(planner, k, kIntrinsics, mm);
  const StaticMapStats after_frames = planner.map_stats();
  CHECK(after_frames.cells == planner.pipeline().info().num_static_cells);
  CHECK(after_frames.cells > 0);
  CHECK(after_frames.boxes == 0);  // no control step yet

  MavState state;
  state.t_s = 29 / 60.0;
  state.x.segment<3>(kPx) = Vec3(0.5 * state.t_s, 0.0, 1.0);
  Goal goal;
  goal.p_w = Vec3(3.0, 0.0, 1.0);
  const PlannerOutput out = planner.on_control(state.t_s, state, goal);
  CHECK(out.valid);
  const StaticMapStats after_control = planner.map_stats();
  CHECK(after_control.cells == after_frames.cells);
  CHECK(after_control.boxes == planner.pipeline().mpc_info().num_static_boxes);
  CHECK(after_control.faces == planner.pipeline().mpc_info().num_static_faces);
  CHECK(after_control.boxes > 0);  // the box 1.75 m ahead is within the 4 m query radius

  // A frame with other intrinsics is not used: nothing changes.
  CameraIntrinsics other = kIntrinsics;
  other.fx += 1.0;
  feed_frame(planner, 30, other, mm);
  CHECK(planner.intrinsics_mismatches() == 1);
  CHECK(planner.map_stats().cells == after_control.cells);
}
