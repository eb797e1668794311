#pragma once
// The core pipeline (dodge::Pipeline) as the executive's Planner. The pipeline is large (~5 MB),
// so it lives on the heap, made once at start-up. Its command is finite and within the input
// bounds whatever its status; NotReady / InvalidInput (its braking command) or the MPC's own
// fallback flag mark the command as the fallback. map_stats() reads what the static map and the
// MPC's static faces were after the last calls from any thread (the status line's).
#include <atomic>
#include <memory>

#include "bebop/piloting_command.hpp"
#include "dodge/pipeline/pipeline.hpp"
#include "executive/planner.hpp"

namespace dodge::onboard {

struct StaticMapStats {
  int cells = 0;  // the map's reported cells after the last frame (PipelineInfo::num_static_cells)
  int boxes = 0;  // static boxes handed to the MPC in the last control step
  int faces = 0;  // static faces the MPC built in that step, summed over its stages
};

class PipelinePlanner final : public Planner {
 public:
  explicit PipelinePlanner(const PipelineParams& params);
  Status init_status() const { return pipeline_->init_status(); }
  void on_depth(const DepthImageView& image, const CameraIntrinsics& intrinsics,
                const PoseEstimate& pose) override;
  PlannerOutput on_control(double t_s, const MavState& state, const Goal& goal) override;
  const Pipeline& pipeline() const { return *pipeline_; }
  long intrinsics_mismatches() const { return intrinsics_mismatches_; }
  StaticMapStats map_stats() const {
    return StaticMapStats{static_cells_.load(std::memory_order_relaxed),
                          static_boxes_.load(std::memory_order_relaxed),
                          static_faces_.load(std::memory_order_relaxed)};
  }

 private:
  std::unique_ptr<Pipeline> pipeline_;
  long intrinsics_mismatches_ = 0;
  // Copies for other threads: the pipeline itself is only touched under the executive's lock.
  std::atomic<int> static_cells_{0}, static_boxes_{0}, static_faces_{0};
};

// The drone settings that make PCMD percentages mean the MPC's bounds (BEBOP_PROTOCOL.md s. 4).
bebop::DroneLimits drone_limits_from(const BebopLimits& limits);

}  // namespace dodge::onboard
