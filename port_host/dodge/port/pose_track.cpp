#include "dodge/port/pose_track.hpp"

#include <cmath>
#include <stdexcept>

#include "dodge/port/csv_reader.hpp"
#include "dodge/port/csv_writer.hpp"

namespace dodge::port {
namespace {

constexpr double kSameTimeS = 1e-6;

[[noreturn]] void fail_at(const CsvTable& t, std::size_t row, const std::string& what) {
  throw std::runtime_error(t.path + ":" + std::to_string(t.line_numbers[row]) + ": " + what);
}

// Checks and normalises one pose read from row `row` of `t`.
PoseEstimate checked_pose(const CsvTable& t, std::size_t row, double time, const Vec3& p,
                          Eigen::Quaterniond q, const Mat3* sigma) {
  if (!std::isfinite(time) || !p.allFinite() || !q.coeffs().allFinite())
    fail_at(t, row, "pose has a NaN or infinite value");
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > 1e-3)
    fail_at(t, row, "quaternion is not unit (norm " + std::to_string(norm) + ")");
  PoseEstimate pose;
  pose.t_s = time;
  pose.p_w = p;
  // Files store a few digits: renormalise what is unit to that precision.
  pose.q_wb = std::abs(norm - 1.0) > 1e-12 ? q.normalized() : q;
  if (sigma) {
    if (!sigma->allFinite()) fail_at(t, row, "covariance has a NaN or infinite value");
    Eigen::LLT<Mat3> llt(*sigma);
    if (llt.info() != Eigen::Success) fail_at(t, row, "covariance is not positive definite");
    pose.sigma_p_w = *sigma;
  }
  return pose;
}

}  // namespace

void PoseTrack::push_back(const PoseEstimate& pose) {
  if (!poses_.empty() && !(pose.t_s > poses_.back().t_s))
    throw std::runtime_error(path_ + ": pose times must increase (" +
                             std::to_string(pose.t_s) + " after " +
                             std::to_string(poses_.back().t_s) + ")");
  poses_.push_back(pose);
}

PoseTrack PoseTrack::read_poses_csv(const std::string& path) {
  const CsvTable t = read_csv(path);
  PoseTrack track;
  track.path_ = path;
  if (t.rows.empty()) throw std::runtime_error(path + ": no poses");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::vector<double>& r = t.rows[i];
    if (r.size() != 8 && r.size() != 14)
      fail_at(t, i, "expected 8 columns (t_s, px, py, pz, qw, qx, qy, qz) or 14 (with the "
                    "covariance sxx, sxy, sxz, syy, syz, szz), got " + std::to_string(r.size()));
    Mat3 sigma;
    if (r.size() == 14) sigma << r[8], r[9], r[10], r[9], r[11], r[12], r[10], r[12], r[13];
    const PoseEstimate pose = checked_pose(t, i, r[0], Vec3(r[1], r[2], r[3]),
                                           Eigen::Quaterniond(r[4], r[5], r[6], r[7]),
                                           r.size() == 14 ? &sigma : nullptr);
    if (!track.poses_.empty() && !(pose.t_s > track.poses_.back().t_s))
      fail_at(t, i, "time " + std::to_string(pose.t_s) + " does not increase");
    track.poses_.push_back(pose);
  }
  return track;
}

PoseTrack PoseTrack::read_tum_groundtruth(const std::string& path) {
  const CsvTable t = read_csv(path);
  PoseTrack track;
  track.path_ = path;
  if (t.rows.empty()) throw std::runtime_error(path + ": no poses");
  // Columns of R_opt_body: dodge's body axes (x forward, y left, z up) in the optical frame.
  Mat3 r_opt_body;
  r_opt_body << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  const Eigen::Quaterniond q_opt_body(r_opt_body);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const std::vector<double>& r = t.rows[i];
    if (r.size() != 8) fail_at(t, i, "expected 'timestamp tx ty tz qx qy qz qw'");
    PoseEstimate pose = checked_pose(t, i, r[0], Vec3(r[1], r[2], r[3]),
                                     Eigen::Quaterniond(r[7], r[4], r[5], r[6]), nullptr);
    pose.q_wb = (pose.q_wb * q_opt_body).normalized();
    if (!track.poses_.empty() && !(pose.t_s > track.poses_.back().t_s))
      fail_at(t, i, "time does not increase");
    track.poses_.push_back(pose);
  }
  return track;
}

bool PoseTrack::lookup(double t_s, PoseEstimate& out) const {
  if (poses_.empty() || !std::isfinite(t_s)) return false;
  if (poses_.size() == 1) {  // a static camera
    out = poses_.front();
    out.t_s = t_s;
    return true;
  }
  // First sample with time >= t_s - tolerance.
  std::size_t lo = 0, hi = poses_.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (poses_[mid].t_s < t_s - kSameTimeS) lo = mid + 1; else hi = mid;
  }
  if (lo == poses_.size()) return false;
  const PoseEstimate& b = poses_[lo];
  if (std::abs(b.t_s - t_s) <= kSameTimeS) {
    out = b;
    return true;
  }
  if (lo == 0) return false;
  const PoseEstimate& a = poses_[lo - 1];
  if (b.t_s - a.t_s > max_gap_s) return false;
  const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
  out = s < 0.5 ? a : b;
  out.t_s = t_s;
  out.p_w = (1.0 - s) * a.p_w + s * b.p_w;
  out.q_wb = a.q_wb.slerp(s, b.q_wb).normalized();
  out.has_gamma = false;
  return true;
}

PoseEstimate PoseTrack::at(double t_s) const {
  PoseEstimate p;
  if (lookup(t_s, p)) return p;
  std::string cover = poses_.empty() ? "no poses"
                                     : "poses cover " + std::to_string(poses_.front().t_s) +
                                           ".." + std::to_string(poses_.back().t_s) + " s";
  throw std::runtime_error(path_ + ": no pose for frame time " + std::to_string(t_s) + " s (" +
                           cover + ", gaps up to " + format_number(max_gap_s) + " s)");
}

void write_poses_csv(const std::string& path, const std::vector<PoseEstimate>& poses) {
  CsvWriter w(path, {"t_s", "px", "py", "pz", "qw", "qx", "qy", "qz", "sxx", "sxy", "sxz", "syy",
                     "syz", "szz"});
  for (const PoseEstimate& p : poses) {
    const Mat3& s = p.sigma_p_w;
    w.row({p.t_s, p.p_w.x(), p.p_w.y(), p.p_w.z(), p.q_wb.w(), p.q_wb.x(), p.q_wb.y(),
           p.q_wb.z(), s(0, 0), s(0, 1), s(0, 2), s(1, 1), s(1, 2), s(2, 2)});
  }
  w.commit();
}

}  // namespace dodge::port
