#include "pose_message.hpp"

#include <cmath>
#include <cstring>

#include "bebop/frame.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/validate.hpp"

namespace dodge::onboard {
namespace {

constexpr std::uint8_t kMagic[4] = {'D', 'P', 'S', 'E'};
constexpr std::uint16_t kVersion = 1;

}  // namespace

const char* to_string(PoseError error) {
  switch (error) {
    case PoseError::None: return "none";
    case PoseError::WrongSize: return "wrong size";
    case PoseError::BadMagic: return "bad magic";
    case PoseError::BadVersion: return "unsupported version";
    case PoseError::BadDimension: return "covariance dimension not 6 or 9";
    case PoseError::NonFinite: return "non-finite number";
    case PoseError::NotUnitQuaternion: return "quaternion not unit";
    case PoseError::BadCovariance: return "covariance not symmetric positive definite";
    case PoseError::OutOfOrder: return "out of order";
    case PoseError::Stale: return "stale";
    case PoseError::FromFuture: return "time in the future";
  }
  return "?";
}

std::size_t encode_pose_message(const PoseMessage& m, std::uint8_t* out, std::size_t capacity) {
  const int n = m.covariance_dim;
  if (n != 6 && n != 9) return 0;
  const std::size_t size = pose_message_size(n);
  if (out == nullptr || capacity < size) return 0;
  std::memcpy(out, kMagic, 4);
  bebop::put_u16(out + 4, kVersion);
  bebop::put_u16(out + 6, static_cast<std::uint16_t>(n));
  bebop::put_u32(out + 8, m.seq);
  bebop::put_f64(out + 12, m.t_s);
  for (int i = 0; i < 3; ++i) bebop::put_f64(out + 20 + 8 * i, m.p_w[i]);
  bebop::put_f64(out + 44, m.q_wb.w());
  bebop::put_f64(out + 52, m.q_wb.x());
  bebop::put_f64(out + 60, m.q_wb.y());
  bebop::put_f64(out + 68, m.q_wb.z());
  for (int i = 0; i < 3; ++i) bebop::put_f64(out + 76 + 8 * i, m.v_w[i]);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) bebop::put_f64(out + kPoseHeaderSize + 8 * (r * n + c), m.covariance(r, c));
  }
  return size;
}

PoseError decode_pose_message(const std::uint8_t* data, std::size_t size, PoseMessage& out) {
  if (data == nullptr || size < kPoseHeaderSize) return PoseError::WrongSize;
  if (std::memcmp(data, kMagic, 4) != 0) return PoseError::BadMagic;
  if (bebop::get_u16(data + 4) != kVersion) return PoseError::BadVersion;
  const int n = bebop::get_u16(data + 6);
  if (n != 6 && n != 9) return PoseError::BadDimension;
  if (size != pose_message_size(n)) return PoseError::WrongSize;
  PoseMessage m;
  m.seq = bebop::get_u32(data + 8);
  m.t_s = bebop::get_f64(data + 12);
  for (int i = 0; i < 3; ++i) m.p_w[i] = bebop::get_f64(data + 20 + 8 * i);
  m.q_wb = Eigen::Quaterniond(bebop::get_f64(data + 44), bebop::get_f64(data + 52), bebop::get_f64(data + 60),
                              bebop::get_f64(data + 68));
  for (int i = 0; i < 3; ++i) m.v_w[i] = bebop::get_f64(data + 76 + 8 * i);
  m.covariance_dim = n;
  m.covariance.setZero();
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) m.covariance(r, c) = bebop::get_f64(data + kPoseHeaderSize + 8 * (r * n + c));
  }
  if (!std::isfinite(m.t_s) || !m.p_w.allFinite() || !m.q_wb.coeffs().allFinite() ||
      !m.v_w.allFinite() || !m.covariance.allFinite()) {
    return PoseError::NonFinite;
  }
  if (std::fabs(m.q_wb.norm() - 1.0) > 1e-3) return PoseError::NotUnitQuaternion;
  m.q_wb.normalize();  // within 1e-3: renormalise to the core's 1e-6
  if (n == 6) m.covariance.block<3, 3>(6, 6) = Mat3::Identity() * 1e-4;
  // The core's own check decides what an SPD covariance is.
  const MavState probe = to_mav_state(m);
  if (validate(probe) != Status::Ok || validate(to_pose_estimate(m)) != Status::Ok) {
    return PoseError::BadCovariance;
  }
  out = m;
  return PoseError::None;
}

PoseEstimate to_pose_estimate(const PoseMessage& m) {
  PoseEstimate p;
  p.t_s = m.t_s;
  p.p_w = m.p_w;
  p.q_wb = m.q_wb;
  p.sigma_p_w = m.covariance.block<3, 3>(0, 0);
  p.has_gamma = false;
  return p;
}

MavState to_mav_state(const PoseMessage& m, double attitude_variance_rad2) {
  MavState s;
  s.t_s = m.t_s;
  const EulerZyx e = euler_from_quaternion(m.q_wb);
  s.x << m.p_w, m.v_w, e.roll, e.pitch, e.yaw;
  s.gamma.setZero();
  if (m.covariance_dim == 9) {
    s.gamma = m.covariance;
  } else {
    s.gamma.block<6, 6>(0, 0) = m.covariance.block<6, 6>(0, 0);
    s.gamma.block<3, 3>(6, 6) = Mat3::Identity() * attitude_variance_rad2;
  }
  return s;
}

PoseError PoseGate::admit(const PoseMessage& m, double now_s) {
  if (have_last_ && (m.seq == last_seq_ || static_cast<std::int32_t>(m.seq - last_seq_) < 0 ||
                     !(m.t_s > last_t_s_))) {
    return PoseError::OutOfOrder;
  }
  if (m.t_s - now_s > limits_.max_future_s) return PoseError::FromFuture;
  if (now_s - m.t_s > limits_.max_age_s) return PoseError::Stale;
  have_last_ = true;
  last_seq_ = m.seq;
  last_t_s_ = m.t_s;
  return PoseError::None;
}

}  // namespace dodge::onboard
