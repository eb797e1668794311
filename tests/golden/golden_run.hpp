#pragma once
// The golden run: the full core Pipeline over a recorded depth sequence, scheduled as the
// onboard loop runs it — every depth frame at its time stamp into on_depth, on_control every
// 60 ms from the first frame's time (a frame due at or before a control step goes first, as in
// the simulator), the control state from the recorded poses (port::state_from_poses) — and
// every output as CSV text whose numbers read back bit-identically (shortest round-trip).
//
//   const Recording rec = load_recording("tests/golden/data/input");
//   GoldenRun run(rec, default_goal(rec));
//   run.run();
//   const GoldenTables t = run.tables();   // t[i] is the text of kTableNames[i]
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dodge/pipeline/pipeline.hpp"
#include "dodge/port/camera_config.hpp"
#include "dodge/port/pose_track.hpp"

namespace dodge::golden {

// One table per output: per frame (statuses, counts), per detection, per track, per selected
// predicted obstacle and stage, per control step (command, MPC status, slack, iterations).
inline constexpr std::array<const char*, 5> kTableNames = {
    "frames.csv", "detections.csv", "tracks.csv", "predictions.csv", "commands.csv"};
using GoldenTables = std::array<std::string, kTableNames.size()>;

// A replay-layout recording decoded into memory once (so interleaved runs share it).
struct Recording {
  std::string dir;
  port::CameraConfig camera;
  port::PoseTrack poses;                 // body poses, for the control state
  std::vector<double> t_s;               // frame times
  std::vector<PoseEstimate> camera_poses;  // per frame, what on_depth gets
  std::vector<std::vector<std::uint16_t>> frames;  // millimetres, row-major
};

// Throws std::runtime_error "file: problem" (port::DepthSequence's messages).
Recording load_recording(const std::string& dir);

// 8 m ahead of the first recorded pose along its x axis (dodge-budget's default goal too).
Goal default_goal(const Recording& recording);

class GoldenRun {
 public:
  static constexpr double kControlPeriodS = 0.060;

  // The pipeline's defaults with the recording's camera. Throws std::runtime_error when the
  // pipeline rejects its parameters for this camera.
  GoldenRun(const Recording& recording, const Goal& goal);
  ~GoldenRun();
  GoldenRun(const GoldenRun&) = delete;
  GoldenRun& operator=(const GoldenRun&) = delete;

  bool done() const;
  // Processes the next event (one frame or one control step). Throws std::runtime_error naming
  // the frame when the pipeline refuses a recorded frame: the recording is then broken.
  void step();
  void run();
  GoldenTables tables() const { return tables_; }

 private:
  void frame(std::size_t i);
  void control(long j);

  const Recording& rec_;
  Goal goal_;
  std::unique_ptr<Pipeline> pipeline_;  // ~5 MB: on the heap
  std::size_t next_frame_ = 0;
  long next_control_ = 0;
  GoldenTables tables_;
};

}  // namespace dodge::golden
