#pragma once
// What the executive needs of the core: detection and tracking at frame rate, and a command
// every control period. PipelinePlanner adapts dodge::Pipeline; tests script their own.
#include "dodge/types.hpp"

namespace dodge::onboard {

struct PlannerOutput {
  bool valid = false;     // u is a command (false: the planner had nothing to say)
  bool fallback = false;  // u is the planner's fallback command, not an MPC solution
  InputVector u = InputVector::Zero();
  int status = 0;         // the planner's own status code, logged as is
  double solve_ms = 0.0;
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual void on_depth(const DepthImageView& image, const CameraIntrinsics& intrinsics,
                        const PoseEstimate& pose) = 0;
  virtual PlannerOutput on_control(double t_s, const MavState& state, const Goal& goal) = 0;
};

}  // namespace dodge::onboard
