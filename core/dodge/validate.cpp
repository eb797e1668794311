#include "dodge/validate.hpp"

#include <cmath>

#include "dodge/math/rotation.hpp"
#include "dodge/math/symmetric.hpp"

namespace dodge {

Status validate(const DepthImageView& image) {
  if (image.data == nullptr) return Status::InvalidInput;
  if (image.width < 1 || image.width > kMaxImageWidth) return Status::InvalidInput;
  if (image.height < 1 || image.height > kMaxImageHeight) return Status::InvalidInput;
  if (image.stride < image.width) return Status::InvalidInput;
  if (!std::isfinite(image.t_s)) return Status::InvalidInput;
  return Status::Ok;
}

Status validate(const CameraIntrinsics& k) {
  if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !(k.fx > 0.0) || !(k.fy > 0.0))
    return Status::InvalidInput;
  if (!std::isfinite(k.cx) || !std::isfinite(k.cy)) return Status::InvalidInput;
  return Status::Ok;
}

Status validate(const PoseEstimate& pose) {
  if (!std::isfinite(pose.t_s) || !all_finite(pose.p_w)) return Status::InvalidInput;
  if (!is_unit_quaternion(pose.q_wb)) return Status::InvalidInput;
  if (!is_covariance(pose.sigma_p_w)) return Status::InvalidInput;
  if (pose.has_gamma && !is_covariance(pose.gamma)) return Status::InvalidInput;
  return Status::Ok;
}

Status validate(const MavState& state) {
  if (!std::isfinite(state.t_s) || !all_finite(state.x)) return Status::InvalidInput;
  if (!is_covariance(state.gamma)) return Status::InvalidInput;
  return Status::Ok;
}

Status validate(const Goal& goal) {
  if (!all_finite(goal.p_w)) return Status::InvalidInput;
  if (goal.has_yaw && !std::isfinite(goal.yaw)) return Status::InvalidInput;
  return Status::Ok;
}

}  // namespace dodge
