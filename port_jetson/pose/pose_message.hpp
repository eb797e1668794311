#pragma once
// The pose input: VIO runs outside dodge (the paper uses S-MSCKF) and sends each estimate as one
// UDP datagram in this little-endian layout, so any estimator can feed the executive.
//
//   offset size  field
//        0    4  magic "DPSE"
//        4    2  u16 version = 1
//        6    2  u16 n, the covariance dimension: 6 = [p v] or 9 = [p v phi theta psi]
//        8    4  u32 seq, the sender's counter (strictly increasing)
//       12    8  f64 t_s, capture time, CLOCK_MONOTONIC seconds of the onboard computer
//       20   24  f64 p_w[3], body origin in the world frame W (x forward, y left, z up), m
//       44   32  f64 q_wb[4] = w x y z, rotates body vectors into W (unit to 1e-3)
//       76   24  f64 v_w[3], velocity in W, m/s
//      100  8n²  f64 covariance, row-major, symmetric positive definite (m², m²/s², rad²)
//   total: 388 bytes (n = 6) or 748 bytes (n = 9)
//
// Decoding rejects a wrong size, magic, version or dimension, non-finite numbers, a quaternion
// that is not unit and a covariance that is not SPD. PoseGate then rejects out-of-order, stale
// and future messages.
#include <cstddef>
#include <cstdint>

#include "dodge/types.hpp"

namespace dodge::onboard {

inline constexpr std::size_t kPoseHeaderSize = 100;
inline constexpr std::size_t pose_message_size(int n) {
  return kPoseHeaderSize + 8u * static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
}
inline constexpr std::size_t kMaxPoseMessageSize = pose_message_size(9);

struct PoseMessage {
  std::uint32_t seq = 0;
  double t_s = 0.0;
  Vec3 p_w = Vec3::Zero();
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();
  Vec3 v_w = Vec3::Zero();
  int covariance_dim = 6;
  StateCovariance covariance = StateCovariance::Identity() * 1e-4;  // top-left n x n used
};

enum class PoseError : std::uint8_t {
  None = 0,
  WrongSize,
  BadMagic,
  BadVersion,
  BadDimension,
  NonFinite,
  NotUnitQuaternion,
  BadCovariance,
  OutOfOrder,
  Stale,
  FromFuture,
};
inline constexpr int kPoseErrorCount = 11;
const char* to_string(PoseError error);

// Writes the message into out; returns its size, 0 when capacity is too small or n not 6 or 9.
std::size_t encode_pose_message(const PoseMessage& message, std::uint8_t* out, std::size_t capacity);
PoseError decode_pose_message(const std::uint8_t* data, std::size_t size, PoseMessage& out);

// The core's inputs from one message: the pose for the detector and tracker, and the MAV state
// x = [p v phi theta psi] with its covariance for the MPC (a 6 x 6 covariance gets
// attitude_variance on the attitude diagonal).
PoseEstimate to_pose_estimate(const PoseMessage& message);
MavState to_mav_state(const PoseMessage& message, double attitude_variance_rad2 = 1e-4);

struct PoseGateLimits {
  double max_age_s = 0.2;     // older than this on arrival: stale
  double max_future_s = 0.05; // newer than now by more: a clock that is not ours
};

// Rejects messages that arrive out of order (seq or time not increasing), stale or from the
// future. now_s is the receiver's CLOCK_MONOTONIC time.
class PoseGate {
 public:
  explicit PoseGate(PoseGateLimits limits = {}) : limits_(limits) {}
  PoseError admit(const PoseMessage& message, double now_s);

 private:
  PoseGateLimits limits_;
  bool have_last_ = false;
  std::uint32_t last_seq_ = 0;
  double last_t_s_ = 0.0;
};

}  // namespace dodge::onboard
