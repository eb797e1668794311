// make_test_sequence DIR FRAMES: writes a small recorded sequence in the replay layout (a wall at
// 4 m with a box 2 m ahead, 64 x 48 pixels at 60 Hz, the camera moving forward at 0.5 m/s)
// for the dry run of dodge-onboard.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "dodge/port/depth_sequence.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_test_sequence DIR FRAMES\n");
    return 2;
  }
  const int frames = std::atoi(argv[2]);
  try {
    dodge::port::CameraConfig camera;
    camera.width = 64;
    camera.height = 48;
    camera.intrinsics = dodge::CameraIntrinsics{32.0 / 0.9490, 24.0 / 0.5543, 31.5, 23.5};
    camera.depth_scale_m = 0.001;
    camera.rate_hz = 60.0;
    dodge::port::DepthSequenceWriter writer(argv[1], camera);
    std::vector<std::uint16_t> mm(64 * 48);
    for (int k = 0; k < frames; ++k) {
      const double t = 100.0 + k / 60.0;
      const double x = 0.5 * (t - 100.0);
      for (int v = 0; v < 48; ++v) {
        for (int u = 0; u < 64; ++u) {
          const bool box = u >= 24 && u < 40 && v >= 12 && v < 40;
          mm[v * 64 + u] = static_cast<std::uint16_t>(1000.0 * ((box ? 2.0 : 4.0) - x));
        }
      }
      dodge::DepthImageView view;
      view.data = mm.data();
      view.width = 64;
      view.height = 48;
      view.stride = 64;
      view.t_s = t;
      dodge::PoseEstimate pose;
      pose.t_s = t;
      pose.p_w = dodge::Vec3(x, 0.0, 1.0);
      writer.write_frame(view, pose);
    }
    writer.finish();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_test_sequence: %s\n", e.what());
    return 1;
  }
  return 0;
}
