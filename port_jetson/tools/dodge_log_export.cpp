// dodge-log-export: turns an onboard binary log into the replay layout (camera.yaml,
// depth/NNNNNN.png, poses.csv, frames.csv) that dodge-replay and dodge-onboard --replay read,
// plus control.csv (one row per control step) and events.txt.
//   dodge-log-export LOG OUTDIR
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dodge/port/csv_writer.hpp"
#include "dodge/port/depth_sequence.hpp"
#include "log/binary_log.hpp"
#include "safety/safety_policy.hpp"

using namespace dodge;
using namespace dodge::onboard;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: dodge-log-export LOG OUTDIR\n");
    return 2;
  }
  const std::string log_path = argv[1], out = argv[2];
  BinaryLogReader reader;
  std::string error;
  if (!reader.open(log_path, error)) {
    std::fprintf(stderr, "dodge-log-export: %s\n", error.c_str());
    return 1;
  }
  try {
    std::error_code ec;
    std::filesystem::create_directories(out, ec);
    if (ec) {
      std::fprintf(stderr, "dodge-log-export: %s: cannot create: %s\n", out.c_str(),
                   ec.message().c_str());
      return 1;
    }
    std::unique_ptr<port::DepthSequenceWriter> frames;
    std::map<std::uint64_t, PoseEstimate> pose_of_frame;  // poses wait for their frame
    port::CsvWriter control(out + "/control.csv",
                            {"t_s", "px", "py", "pz", "vx", "vy", "vz", "phi", "theta", "psi",
                             "phi_c", "theta_c", "vz_c", "psi_rate_c", "mode", "reason",
                             "have_plan", "fallback", "pcmd_flag", "roll", "pitch", "yaw", "gaz",
                             "flying_state", "link_lost", "dry_run", "depth_age_s", "pose_age_s",
                             "solve_ms", "planner_status"});
    std::ofstream events(out + "/events.txt");
    LogRecord r;
    long depth = 0, skipped = 0;
    while (reader.next(r)) {
      switch (r.type) {
        case LogRecordType::Pose: {
          PoseEstimate p;
          p.t_s = r.pose.t_s;
          p.p_w = r.pose.p_w;
          p.q_wb = r.pose.q_wb.normalized();
          p.sigma_p_w = r.pose.sigma_p_w;
          pose_of_frame[r.pose.frame] = p;
          break;
        }
        case LogRecordType::Depth: {
          const auto it = pose_of_frame.find(r.frame);
          if (it == pose_of_frame.end()) {
            ++skipped;  // its pose record was dropped by a full ring
            break;
          }
          if (!frames) {
            port::CameraConfig camera;
            camera.width = r.width;
            camera.height = r.height;
            camera.intrinsics = r.intrinsics;
            camera.depth_scale_m = 0.001;
            frames = std::make_unique<port::DepthSequenceWriter>(out, camera);
          }
          DepthImageView view;
          view.data = r.depth_mm.data();
          view.width = r.width;
          view.height = r.height;
          view.stride = r.width;
          view.t_s = r.t_s;
          PoseEstimate pose = it->second;
          pose.t_s = r.t_s;  // the replay layout keys poses by frame time
          frames->write_frame(view, pose);
          pose_of_frame.erase(pose_of_frame.begin(), std::next(it));
          ++depth;
          break;
        }
        case LogRecordType::Control: {
          const ControlRecord& c = r.control;
          std::vector<double> row = {c.t_s};
          for (int i = 0; i < kStateDim; ++i) row.push_back(c.x[i]);
          for (int i = 0; i < kInputDim; ++i) row.push_back(c.u[i]);
          for (double v : {double(c.mode), double(c.reason), double(c.have_plan),
                           double(c.fallback), double(c.pcmd_flag), double(c.roll),
                           double(c.pitch), double(c.yaw), double(c.gaz), double(c.flying_state),
                           double(c.link_lost), double(c.dry_run), c.depth_age_s, c.pose_age_s,
                           c.solve_ms, double(c.planner_status)}) {
            row.push_back(v);
          }
          control.row(row);
          break;
        }
        case LogRecordType::Event: events << r.t_s << " " << r.text << "\n"; break;
      }
    }
    if (!reader.error().empty()) {
      std::fprintf(stderr, "dodge-log-export: %s (the records before it are exported)\n",
                   reader.error().c_str());
    }
    if (frames) frames->finish();
    control.commit();
    std::printf("dodge-log-export: %ld depth frames (%ld without a pose skipped), %zu control "
                "steps -> %s\n",
                depth, skipped, control.rows(), out.c_str());
    return reader.error().empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dodge-log-export: %s\n", e.what());
    return 1;
  }
}
