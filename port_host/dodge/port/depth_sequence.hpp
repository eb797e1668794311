#pragma once
// A recorded depth sequence on disk, in one of two layouts (harness/README.md):
//  - dodge's replay layout: camera.yaml, depth/NNNNNN.png (16-bit), poses.csv, and frames.csv
//    (frame, t_s) or camera.yaml's rate_hz for the frame times; optional obstacles_truth.csv;
//  - TUM RGB-D: depth.txt (timestamp, file), groundtruth.txt, 16-bit PNGs at 5000 per metre,
//    the Freiburg default intrinsics unless a camera.yaml is beside them.
// open() checks everything that can be checked without decoding the images (the layout, the
// camera, that a pose covers every frame time), so a bad sequence fails before any output.
#include <cstdint>
#include <string>
#include <vector>

#include "dodge/port/camera_config.hpp"
#include "dodge/port/pose_track.hpp"
#include "dodge/types.hpp"

namespace dodge::port {

struct FrameRef {
  int index = 0;      // frame number (NNNNNN), or the line's rank in TUM's depth.txt
  double t_s = 0.0;
  std::string path;
};

enum class SequenceLayout : unsigned char { Dodge, Tum };

class DepthSequence {
 public:
  // Throws std::runtime_error with a one-line "file: problem" message.
  static DepthSequence open(const std::string& dir);

  SequenceLayout layout() const { return layout_; }
  const CameraConfig& camera() const { return camera_; }
  const std::vector<FrameRef>& frames() const { return frames_; }
  const PoseTrack& poses() const { return poses_; }
  // obstacles_truth.csv when present, else empty.
  const std::string& truth_path() const { return truth_path_; }

  // Decodes frame i into `mm` (row-major, width*height, millimetres, 0 = no data). Throws for
  // an unreadable file, a PNG that is not 16-bit grayscale, or a size other than camera.yaml's.
  void read_frame(std::size_t i, std::vector<std::uint16_t>& mm) const;
  // The camera pose (camera_to_body applied) at frame i's time.
  PoseEstimate camera_pose_of(std::size_t i) const;

 private:
  SequenceLayout layout_ = SequenceLayout::Dodge;
  CameraConfig camera_;
  std::vector<FrameRef> frames_;
  PoseTrack poses_;
  std::string truth_path_;
};

// Writes a sequence in dodge's replay layout. Frames go to depth/ as they come; camera.yaml,
// frames.csv and poses.csv appear only at finish(), so an interrupted writer leaves a sequence
// that fails to open instead of one that looks complete.
class DepthSequenceWriter {
 public:
  DepthSequenceWriter(const std::string& dir, const CameraConfig& camera);
  // `body_pose` is the pose estimate the frame was processed with (its t_s is the frame time).
  void write_frame(const DepthImageView& image_mm, const PoseEstimate& body_pose);
  void finish();
  int frames_written() const { return next_index_; }

 private:
  std::string dir_;
  CameraConfig camera_;
  std::vector<PoseEstimate> poses_;
  std::vector<double> times_;
  int next_index_ = 0;
};

// The replay layout's depth file name for a frame number: "depth/000042.png".
std::string frame_file_name(int index);

}  // namespace dodge::port
