#pragma once
// What the executive sends the drone each control step, decided from the ages of its inputs,
// the link, the operator and the planner's status. Pure logic: time comes in with the inputs,
// so every rule is tested without sleeping.
//   operator stop (SIGINT)            -> land
//   Bebop link lost                   -> land
//   depth or pose older than 1 s      -> land
//   depth > 100 ms or pose > 200 ms   -> hover (zero PCMD; the drone holds its position)
//   no plan yet                       -> hover
//   planner in fallback               -> the planner's fallback command
//   otherwise                         -> the planner's command
// Land latches: once decided it stays, whatever the inputs do next.
#include <cstdint>

#include "bebop/piloting_command.hpp"
#include "dodge/param/table.hpp"
#include "dodge/types.hpp"

namespace dodge::onboard {

// The input ages that decide hover and land, declared in safety_thresholds.def.
struct SafetyThresholds {
#include "dodge/param/fields.inc"
#include "safety/safety_thresholds.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, SafetyThresholds> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "safety/safety_thresholds.def"
#include "dodge/param/undef.inc"
}

enum class FlightMode : std::uint8_t { Track, Fallback, Hover, Land };

enum class SafetyReason : std::uint8_t {
  Nominal,
  PlannerFallback,
  NoPlan,
  DepthStale,
  PoseStale,
  InputsLost,    // depth or pose older than the land threshold
  LinkLost,
  OperatorStop,
};

const char* to_string(FlightMode mode);
const char* to_string(SafetyReason reason);

struct SafetyInputs {
  double now_s = 0.0;
  double last_depth_s = -1e300;  // arrival times on the executive's monotonic clock
  double last_pose_s = -1e300;
  bool link_lost = false;
  bool operator_stop = false;
  bool have_plan = false;        // the planner produced a command this step
  bool planner_fallback = false; // ... and it is the planner's fallback command
};

struct SafetyDecision {
  FlightMode mode = FlightMode::Hover;
  SafetyReason reason = SafetyReason::NoPlan;
  double depth_age_s = 0.0;
  double pose_age_s = 0.0;
};

class SafetyPolicy {
 public:
  explicit SafetyPolicy(SafetyThresholds thresholds = {}) : thresholds_(thresholds) {}
  SafetyDecision decide(const SafetyInputs& in);
  bool landing() const { return landing_; }
  SafetyReason landing_reason() const { return landing_reason_; }
  const SafetyThresholds& thresholds() const { return thresholds_; }

 private:
  SafetyThresholds thresholds_;
  bool landing_ = false;
  SafetyReason landing_reason_ = SafetyReason::Nominal;
};

// The PCMD for a decision: the planner's u (clipped by PilotingCommand) for Track and
// Fallback, hover otherwise.
bebop::PilotingCommand piloting_for(const SafetyDecision& decision, const InputVector& u,
                                    const bebop::DroneLimits& limits);

}  // namespace dodge::onboard
