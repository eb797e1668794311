#include "dodge/port/depth_sequence.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "dodge/port/csv_reader.hpp"
#include "dodge/port/csv_writer.hpp"
#include "png16/png16.hpp"

namespace fs = std::filesystem;

namespace dodge::port {
namespace {

// TUM RGB-D: depth at 5000 units per metre; intrinsics of the Freiburg 1 depth camera as the
// dataset documents them, when no camera.yaml is given.
CameraConfig tum_default_camera() {
  CameraConfig c;
  c.width = 640;
  c.height = 480;
  c.intrinsics = CameraIntrinsics{591.1, 590.1, 331.0, 234.0};
  c.depth_scale_m = 1.0 / 5000.0;
  return c;
}

bool is_frame_name(const std::string& name, int& index) {
  if (name.size() != 10 || name.substr(6) != ".png") return false;
  for (int i = 0; i < 6; ++i)
    if (name[i] < '0' || name[i] > '9') return false;
  index = std::stoi(name.substr(0, 6));
  return true;
}

std::vector<FrameRef> dodge_frames(const fs::path& dir, const CameraConfig& camera) {
  const fs::path depth = dir / "depth";
  if (!fs::is_directory(depth)) throw std::runtime_error(depth.string() + ": no such directory");
  std::vector<FrameRef> frames;
  for (const auto& entry : fs::directory_iterator(depth)) {
    FrameRef f;
    if (!is_frame_name(entry.path().filename().string(), f.index)) continue;
    f.path = entry.path().string();
    frames.push_back(f);
  }
  if (frames.empty()) throw std::runtime_error(depth.string() + ": no NNNNNN.png frames");
  std::sort(frames.begin(), frames.end(),
            [](const FrameRef& a, const FrameRef& b) { return a.index < b.index; });

  const fs::path times_file = dir / "frames.csv";
  if (fs::exists(times_file)) {
    const CsvTable t = read_csv(times_file.string());
    std::vector<std::pair<int, double>> times;
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      if (t.rows[i].size() != 2 || !std::isfinite(t.rows[i][1]))
        throw std::runtime_error(times_file.string() + ":" + std::to_string(t.line_numbers[i]) +
                                 ": expected 'frame, t_s' with a finite time");
      times.emplace_back(static_cast<int>(t.rows[i][0]), t.rows[i][1]);
    }
    for (FrameRef& f : frames) {
      const auto it = std::find_if(times.begin(), times.end(),
                                   [&](const auto& p) { return p.first == f.index; });
      if (it == times.end())
        throw std::runtime_error(times_file.string() + ": no time for frame " +
                                 std::to_string(f.index) + " (" + f.path + ")");
      f.t_s = it->second;
    }
  } else {
    if (!(camera.rate_hz > 0.0))
      throw std::runtime_error((dir / "camera.yaml").string() +
                               ": rate_hz is needed for the frame times when there is no frames.csv");
    for (FrameRef& f : frames) f.t_s = f.index / camera.rate_hz;
  }
  return frames;
}

std::vector<FrameRef> tum_frames(const fs::path& dir) {
  const std::string list = (dir / "depth.txt").string();
  std::ifstream in(list);
  if (!in) throw std::runtime_error(list + ": cannot open file");
  std::vector<FrameRef> frames;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    FrameRef f;
    std::string name;
    if (!(fields >> f.t_s >> name) || !std::isfinite(f.t_s))
      throw std::runtime_error(list + ":" + std::to_string(number) + ": expected 'timestamp filename'");
    f.index = static_cast<int>(frames.size());
    f.path = (dir / name).string();
    frames.push_back(f);
  }
  if (frames.empty()) throw std::runtime_error(list + ": no frames");
  return frames;
}

}  // namespace

std::string frame_file_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "depth/%06d.png", index);
  return name;
}

DepthSequence DepthSequence::open(const std::string& dir_name) {
  const fs::path dir(dir_name);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir_name + ": no such directory");
  DepthSequence s;
  const fs::path camera_file = dir / "camera.yaml";
  if (fs::exists(dir / "depth.txt")) {
    s.layout_ = SequenceLayout::Tum;
    s.camera_ = fs::exists(camera_file) ? read_camera_config(camera_file.string())
                                        : tum_default_camera();
    s.frames_ = tum_frames(dir);
    s.poses_ = PoseTrack::read_tum_groundtruth((dir / "groundtruth.txt").string());
  } else {
    if (!fs::exists(camera_file))
      throw std::runtime_error(camera_file.string() +
                               ": missing (not a replay layout, nor TUM's depth.txt)");
    s.layout_ = SequenceLayout::Dodge;
    s.camera_ = read_camera_config(camera_file.string());
    s.frames_ = dodge_frames(dir, s.camera_);
    s.poses_ = PoseTrack::read_poses_csv((dir / "poses.csv").string());
    if (fs::exists(dir / "obstacles_truth.csv")) s.truth_path_ = (dir / "obstacles_truth.csv").string();
  }
  for (const FrameRef& f : s.frames_) {
    PoseEstimate unused;
    if (!s.poses_.lookup(f.t_s, unused)) s.poses_.at(f.t_s);  // throws the message
  }
  return s;
}

void DepthSequence::read_frame(std::size_t i, std::vector<std::uint16_t>& mm) const {
  const FrameRef& f = frames_.at(i);
  png16::Image image;
  std::string error;
  if (!png16::read(f.path, image, error)) throw std::runtime_error(error);
  if (image.width != camera_.width || image.height != camera_.height) {
    const std::string size = std::to_string(image.width) + "x" + std::to_string(image.height);
    const std::string expected = std::to_string(camera_.width) + "x" + std::to_string(camera_.height);
    throw std::runtime_error(f.path + ": image is " + size + " but the sequence is " + expected +
                             (i > 0 ? " (size changes mid-sequence)" : " (camera.yaml)"));
  }
  mm.resize(image.pixels.size());
  // Convert to millimetres; 0 stays "no data", values beyond 65.535 m saturate.
  const double to_mm = camera_.depth_scale_m * 1000.0;
  if (to_mm == 1.0) {
    mm = image.pixels;
    return;
  }
  for (std::size_t k = 0; k < mm.size(); ++k)
    mm[k] = static_cast<std::uint16_t>(std::min(65535.0, std::round(image.pixels[k] * to_mm)));
}

PoseEstimate DepthSequence::camera_pose_of(std::size_t i) const {
  return camera_pose(poses_.at(frames_.at(i).t_s), camera_);
}

DepthSequenceWriter::DepthSequenceWriter(const std::string& dir, const CameraConfig& camera)
    : dir_(dir), camera_(camera) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / "depth", ec);
  if (ec) throw std::runtime_error(dir_ + ": cannot create directory: " + ec.message());
}

void DepthSequenceWriter::write_frame(const DepthImageView& image, const PoseEstimate& pose) {
  std::string error;
  const std::string path = (fs::path(dir_) / frame_file_name(next_index_)).string();
  if (!png16::write(path, image.data, image.width, image.height, image.stride, error))
    throw std::runtime_error(error);
  poses_.push_back(pose);
  times_.push_back(image.t_s);
  ++next_index_;
}

void DepthSequenceWriter::finish() {
  write_poses_csv((fs::path(dir_) / "poses.csv").string(), poses_);
  CsvWriter frames((fs::path(dir_) / "frames.csv").string(), {"frame", "t_s"});
  for (std::size_t i = 0; i < times_.size(); ++i) frames.row({static_cast<double>(i), times_[i]});
  frames.commit();
  write_camera_config((fs::path(dir_) / "camera.yaml").string(), camera_);
}

}  // namespace dodge::port
