// Depth sequences on disk: the replay layout round-trips bit-identically, TUM's layout reads
// with its scale, and every bad input is refused with one line naming the file and the problem.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/port/depth_sequence.hpp"
#include "dodge/port/csv_writer.hpp"
#include "png16/png16.hpp"
#include "support/temp_dir.hpp"

using namespace dodge;
using namespace dodge::port;
using dodge::test::TempDir;
namespace fs = std::filesystem;

namespace {

CameraConfig small_camera() {
  CameraConfig c;
  c.width = 8;
  c.height = 6;
  c.intrinsics = CameraIntrinsics{5.0, 5.5, 3.5, 2.5};
  c.rate_hz = 60.0;
  return c;
}

std::vector<std::uint16_t> ramp(int w, int h, int offset) {
  std::vector<std::uint16_t> px(w * h);
  for (int i = 0; i < w * h; ++i) px[i] = static_cast<std::uint16_t>(1000 + 37 * i + offset);
  px[3] = 0;  // no data stays no data
  return px;
}

PoseEstimate pose_at(double t) {
  PoseEstimate p;
  p.t_s = t;
  p.p_w = Vec3(0.1 * t, -0.2, 1.0 + t);
  p.q_wb = quaternion_from_euler(EulerZyx{0.01, -0.02, 0.3 + t});
  p.sigma_p_w = Mat3::Identity() * 0.0016;
  p.sigma_p_w(0, 1) = p.sigma_p_w(1, 0) = 0.0001;
  return p;
}

// A three-frame sequence written by the writer.
void write_sequence(const std::string& dir) {
  DepthSequenceWriter w(dir, small_camera());
  for (int k = 0; k < 3; ++k) {
    const std::vector<std::uint16_t> px = ramp(8, 6, k);
    DepthImageView v{px.data(), 8, 6, 8, k / 60.0};
    w.write_frame(v, pose_at(k / 60.0));
  }
  w.finish();
}

std::string open_error(const std::string& dir) {
  try {
    DepthSequence s = DepthSequence::open(dir);
    std::vector<std::uint16_t> mm;
    for (std::size_t i = 0; i < s.frames().size(); ++i) s.read_frame(i, mm);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);  // one line
    return msg;
  }
  FAIL("sequence in " << dir << " was accepted");
  return "";
}

}  // namespace

TEST_CASE("the replay layout round-trips frames, times and poses bit-identically", "[replay]") {
  TempDir dir;
  write_sequence(dir.path().string());
  const DepthSequence s = DepthSequence::open(dir.path().string());
  CHECK(s.layout() == SequenceLayout::Dodge);
  CHECK(s.camera().width == 8);
  CHECK(s.camera().intrinsics.fy == 5.5);
  REQUIRE(s.frames().size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    std::vector<std::uint16_t> mm;
    s.read_frame(k, mm);
    CHECK(mm == ramp(8, 6, static_cast<int>(k)));
    CHECK(s.frames()[k].t_s == k / 60.0);
    const PoseEstimate expected = pose_at(k / 60.0), got = s.camera_pose_of(k);
    CHECK(got.p_w == expected.p_w);
    CHECK(got.q_wb.coeffs() == expected.q_wb.coeffs());
    CHECK(got.sigma_p_w == expected.sigma_p_w);
  }
}

TEST_CASE("an interrupted writer leaves no sequence that opens", "[replay]") {
  TempDir dir;
  {
    DepthSequenceWriter w(dir.path().string(), small_camera());
    const std::vector<std::uint16_t> px = ramp(8, 6, 0);
    w.write_frame(DepthImageView{px.data(), 8, 6, 8, 0.0}, pose_at(0.0));
  }  // no finish()
  CHECK_THAT(open_error(dir.path().string()), Catch::Contains("camera.yaml: missing"));
}

TEST_CASE("poses between samples are interpolated; a single pose is a static camera", "[replay]") {
  PoseTrack track;
  track.push_back(pose_at(0.0));
  PoseEstimate p;
  REQUIRE(track.lookup(5.0, p));
  CHECK(p.p_w == pose_at(0.0).p_w);
  track.push_back(pose_at(0.1));
  REQUIRE(track.lookup(0.05, p));
  CHECK(p.p_w.isApprox(0.5 * (pose_at(0.0).p_w + pose_at(0.1).p_w)));
  CHECK_FALSE(track.lookup(0.2, p));
  CHECK_FALSE(track.lookup(-0.1, p));
  track.push_back(pose_at(0.5));  // a 0.4 s gap is not bridged
  CHECK_FALSE(track.lookup(0.3, p));
}

TEST_CASE("camera_to_body moves the camera pose off the body pose", "[replay]") {
  CameraConfig c = small_camera();
  c.t_bc = Vec3(0.1, 0, 0.05);
  c.q_bc = quaternion_from_euler(EulerZyx{0, 0.2, 0});
  TempDir dir;
  write_camera_config(dir.file("camera.yaml"), c);
  const CameraConfig back = read_camera_config(dir.file("camera.yaml"));
  CHECK(back.t_bc == c.t_bc);
  CHECK(back.q_bc.angularDistance(c.q_bc) < 1e-12);
  PoseEstimate body;
  body.q_wb = quaternion_from_euler(EulerZyx{0, 0, kPi / 2});
  const PoseEstimate cam = camera_pose(body, back);
  CHECK(cam.p_w.isApprox(Vec3(0, 0.1, 0.05)));
}

TEST_CASE("the TUM RGB-D layout reads at 5000 per metre with optical-frame poses", "[replay]") {
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  std::vector<std::uint16_t> px(640 * 480, 0);
  px[0] = 5000;   // 1 m
  px[1] = 12345;  // 2.469 m
  std::string error;
  REQUIRE(png16::write(dir.file("depth/1.000000.png"), px.data(), 640, 480, 640, error));
  dir.write("depth.txt", "# depth maps\n# file: 'x'\n1.000000 depth/1.000000.png\n");
  // Camera looking along world +x: optical z = world x, optical x = world -y, y = world -z.
  // That rotation is q = (0.5, -0.5, 0.5, -0.5) (w, x, y, z).
  dir.write("groundtruth.txt",
            "# timestamp tx ty tz qx qy qz qw\n0.99 1 2 3 -0.5 0.5 -0.5 0.5\n"
            "1.01 1 2 3 -0.5 0.5 -0.5 0.5\n");
  const DepthSequence s = DepthSequence::open(dir.path().string());
  CHECK(s.layout() == SequenceLayout::Tum);
  std::vector<std::uint16_t> mm;
  s.read_frame(0, mm);
  CHECK(mm[0] == 1000);
  CHECK(mm[1] == 2469);
  CHECK(mm[2] == 0);
  const PoseEstimate p = s.camera_pose_of(0);
  CHECK(p.p_w == Vec3(1, 2, 3));
  // dodge's body frame is then aligned with the world.
  CHECK(p.q_wb.angularDistance(Eigen::Quaterniond::Identity()) < 1e-9);
}

TEST_CASE("bad replay input is refused with the file and the problem", "[replay]") {
  TempDir dir;
  const std::string d = dir.path().string();
  write_sequence(d);

  SECTION("not a directory") {
    CHECK_THAT(open_error(d + "/nope"), Catch::Contains("nope: no such directory"));
  }
  SECTION("8-bit PNG") {
    cv::Mat eight(6, 8, CV_8UC1, cv::Scalar(7));
    REQUIRE(cv::imwrite(dir.file("depth/000001.png"), eight));
    CHECK_THAT(open_error(d), Catch::Contains("000001.png") && Catch::Contains("8-bit"));
  }
  SECTION("colour PNG") {
    cv::Mat colour(6, 8, CV_16UC3, cv::Scalar(1, 2, 3));
    REQUIRE(cv::imwrite(dir.file("depth/000002.png"), colour));
    CHECK_THAT(open_error(d), Catch::Contains("000002.png") && Catch::Contains("grayscale"));
  }
  SECTION("size changing mid-sequence") {
    const std::vector<std::uint16_t> px(10 * 6, 500);
    std::string error;
    REQUIRE(png16::write(dir.file("depth/000002.png"), px.data(), 10, 6, 10, error));
    CHECK_THAT(open_error(d), Catch::Contains("000002.png: image is 10x6 but the sequence is 8x6 "
                                              "(size changes mid-sequence)"));
  }
  SECTION("unreadable (truncated) PNG") {
    std::ofstream(dir.file("depth/000001.png")) << "\x89PNG\r\n";
    CHECK_THAT(open_error(d), Catch::Contains("000001.png"));
  }
  SECTION("missing pose for a frame time") {
    dir.write("poses.csv", "t_s,px,py,pz,qw,qx,qy,qz\n0,0,0,1,1,0,0,0\n0.0166,0,0,1,1,0,0,0\n");
    CHECK_THAT(open_error(d), Catch::Contains("poses.csv: no pose for frame time 0.016667 s"));
  }
  SECTION("NaN in a pose") {
    dir.write("poses.csv", "t_s,px,py,pz,qw,qx,qy,qz\n0,0,0,1,1,0,0,0\n0.02,nan,0,1,1,0,0,0\n");
    CHECK_THAT(open_error(d), Catch::Contains("poses.csv:3: pose has a NaN"));
  }
  SECTION("text in a pose") {
    dir.write("poses.csv", "t_s,px,py,pz,qw,qx,qy,qz\n0,0,0,1,1,0,x,0\n");
    CHECK_THAT(open_error(d), Catch::Contains("poses.csv:2: field 7 'x' is not a number"));
  }
  SECTION("non-unit quaternion") {
    dir.write("poses.csv", "0,0,0,1,2,0,0,0\n");
    CHECK_THAT(open_error(d), Catch::Contains("poses.csv:1: quaternion is not unit"));
  }
  SECTION("wrong column count") {
    dir.write("poses.csv", "0,0,0,1,1,0,0\n");
    CHECK_THAT(open_error(d), Catch::Contains("poses.csv:1: expected 8 columns"));
  }
  SECTION("missing poses.csv") {
    fs::remove(dir.file("poses.csv"));
    CHECK_THAT(open_error(d), Catch::Contains("poses.csv: cannot open"));
  }
  SECTION("frame without a time") {
    dir.write("frames.csv", "frame,t_s\n0,0\n1,0.0166\n");
    CHECK_THAT(open_error(d), Catch::Contains("frames.csv: no time for frame 2"));
  }
  SECTION("camera.yaml with an unknown key") {
    dir.write("camera.yaml", "width: 8\nheight: 6\nfx: 5\nfy: 5\ncx: 3\ncy: 2\nfocal: 3\n");
    CHECK_THAT(open_error(d), Catch::Contains("camera.yaml:7: focal: unknown key"));
  }
  SECTION("no frame times at all") {
    fs::remove(dir.file("frames.csv"));
    dir.write("camera.yaml", "width: 8\nheight: 6\nfx: 5\nfy: 5\ncx: 3\ncy: 2\n");
    CHECK_THAT(open_error(d), Catch::Contains("rate_hz is needed"));
  }
}

TEST_CASE("CSV logs appear only when committed", "[replay]") {
  TempDir dir;
  const std::string path = dir.file("log.csv");
  {
    CsvWriter w(path, {"a", "b"});
    w.row({1.0, 0.1});
    CHECK_THROWS_AS(w.row({1.0}), std::logic_error);
  }
  CHECK_FALSE(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".partial"));
  CsvWriter w(path, {"a", "b"});
  w.row({1.0, 0.1});
  w.commit();
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  CHECK(header == "a,b");
  CHECK(row == "1,0.1");
}
