#pragma once
// The core pipeline (dodge::Pipeline) as the executive's Planner. The pipeline is large (~5 MB),
// so it lives on the heap, made once at start-up. Its command is finite and within the input
// bounds whatever its status; NotReady / InvalidInput (its braking command) or the MPC's own
// fallback flag mark the command as the fallback.
#include <memory>

#include "bebop/piloting_command.hpp"
#include "dodge/pipeline/pipeline.hpp"
#include "executive/planner.hpp"

namespace dodge::onboard {

class PipelinePlanner final : public Planner {
 public:
  explicit PipelinePlanner(const PipelineParams& params);
  Status init_status() const { return pipeline_->init_status(); }
  void on_depth(const DepthImageView& image, const CameraIntrinsics& intrinsics,
                const PoseEstimate& pose) override;
  PlannerOutput on_control(double t_s, const MavState& state, const Goal& goal) override;
  const Pipeline& pipeline() const { return *pipeline_; }
  long intrinsics_mismatches() const { return intrinsics_mismatches_; }

 private:
  std::unique_ptr<Pipeline> pipeline_;
  long intrinsics_mismatches_ = 0;
};

// The drone settings that make PCMD percentages mean the MPC's bounds (BEBOP_PROTOCOL.md s. 4).
bebop::DroneLimits drone_limits_from(const BebopLimits& limits);

}  // namespace dodge::onboard
