#pragma once
// A time series of body poses with their position covariance, from the replay layout's
// poses.csv or TUM RGB-D's groundtruth.txt, looked up at frame times.
//
// poses.csv: one header row (optional), then t_s, px, py, pz, qw, qx, qy, qz and optionally the
// position covariance's upper triangle sxx, sxy, sxz, syy, syz, szz (m^2); quaternions rotate
// body vectors into the world (body = dodge's camera frame, x along the optical axis).
// A file with one line is a static camera: that pose holds at every time.
#include <string>
#include <vector>

#include "dodge/types.hpp"

namespace dodge::port {

class PoseTrack {
 public:
  // The replay layout's poses.csv. Throws std::runtime_error "file:line: problem" for NaN,
  // non-unit quaternions, non-positive-definite covariances, times going backwards or a wrong
  // column count.
  static PoseTrack read_poses_csv(const std::string& path);
  // TUM RGB-D groundtruth.txt ("timestamp tx ty tz qx qy qz qw", camera optical frame: z
  // forward, x right, y down), converted to dodge's body frame.
  static PoseTrack read_tum_groundtruth(const std::string& path);

  // The pose at t_s: the sample itself within 1 us of its time, else interpolated (linear
  // position, slerp attitude, covariance of the nearer sample) between samples at most
  // max_gap_s apart. False when no pose covers t_s.
  bool lookup(double t_s, PoseEstimate& out) const;
  // As lookup(), but throws "<file>: no pose for frame time T s (poses cover A..B s)".
  PoseEstimate at(double t_s) const;

  const std::string& path() const { return path_; }
  std::size_t size() const { return poses_.size(); }
  const std::vector<PoseEstimate>& poses() const { return poses_; }
  double max_gap_s = 0.2;

  // Appends one pose (for building tracks in code and tests); times must increase.
  void push_back(const PoseEstimate& pose);

 private:
  std::string path_;
  std::vector<PoseEstimate> poses_;
};

// Writes a poses.csv (atomically) that read_poses_csv() reads back bit-identically.
void write_poses_csv(const std::string& path, const std::vector<PoseEstimate>& poses);

}  // namespace dodge::port
