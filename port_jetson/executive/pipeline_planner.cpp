#include "pipeline_planner.hpp"

#include <cmath>

#include "net/socket.hpp"

namespace dodge::onboard {

PipelinePlanner::PipelinePlanner(const PipelineParams& params)
    : pipeline_(std::make_unique<Pipeline>(params)) {}

void PipelinePlanner::on_depth(const DepthImageView& image, const CameraIntrinsics& intrinsics,
                               const PoseEstimate& pose) {
  // The pipeline's geometry is fixed at construction from the camera; a frame that disagrees
  // would be detected with the wrong rays, so it is counted and not used.
  const CameraIntrinsics k = pipeline_->params().camera.intrinsics();
  if (std::fabs(k.fx - intrinsics.fx) > 1e-6 || std::fabs(k.fy - intrinsics.fy) > 1e-6 ||
      std::fabs(k.cx - intrinsics.cx) > 1e-6 || std::fabs(k.cy - intrinsics.cy) > 1e-6) {
    ++intrinsics_mismatches_;
    return;
  }
  pipeline_->on_depth(image, pose);
  static_cells_.store(pipeline_->info().num_static_cells, std::memory_order_relaxed);
}

PlannerOutput PipelinePlanner::on_control(double t_s, const MavState& state, const Goal& goal) {
  PlannerOutput out;
  const std::int64_t t0 = net::monotonic_ns();
  const Status s = pipeline_->on_control(t_s, state, goal, &out.u);
  out.solve_ms = static_cast<double>(net::monotonic_ns() - t0) * 1e-6;
  out.valid = out.u.allFinite();
  // Refused inputs give the pipeline's braking command; MaxIterations or CapacityExceeded still
  // give an MPC solution, so only the MPC's own flag marks those as fallback.
  out.fallback = s == Status::NotReady || s == Status::InvalidInput || pipeline_->mpc_info().fallback;
  out.status = static_cast<int>(s);
  static_boxes_.store(pipeline_->mpc_info().num_static_boxes, std::memory_order_relaxed);
  static_faces_.store(pipeline_->mpc_info().num_static_faces, std::memory_order_relaxed);
  return out;
}

bebop::DroneLimits drone_limits_from(const BebopLimits& limits) {
  constexpr double kRadToDeg = 57.295779513082320876798;
  return bebop::DroneLimits{limits.max_tilt_rad * kRadToDeg, limits.max_vz_cmd_mps,
                            limits.max_yaw_rate_rad_s * kRadToDeg};
}

}  // namespace dodge::onboard
