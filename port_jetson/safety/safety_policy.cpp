#include "safety_policy.hpp"

#include <cmath>

namespace dodge::onboard {
namespace {

// An age that is not a number (a missing or corrupt time) counts as infinitely old.
double age(double now_s, double then_s) {
  const double a = now_s - then_s;
  if (std::isnan(a)) return HUGE_VAL;
  return a < 0.0 ? 0.0 : a;
}

}  // namespace

const char* to_string(FlightMode mode) {
  switch (mode) {
    case FlightMode::Track: return "track";
    case FlightMode::Fallback: return "fallback";
    case FlightMode::Hover: return "hover";
    case FlightMode::Land: return "land";
  }
  return "?";
}

const char* to_string(SafetyReason reason) {
  switch (reason) {
    case SafetyReason::Nominal: return "nominal";
    case SafetyReason::PlannerFallback: return "planner_fallback";
    case SafetyReason::NoPlan: return "no_plan";
    case SafetyReason::DepthStale: return "depth_stale";
    case SafetyReason::PoseStale: return "pose_stale";
    case SafetyReason::InputsLost: return "inputs_lost";
    case SafetyReason::LinkLost: return "link_lost";
    case SafetyReason::OperatorStop: return "operator_stop";
  }
  return "?";
}

SafetyDecision SafetyPolicy::decide(const SafetyInputs& in) {
  SafetyDecision d;
  d.depth_age_s = age(in.now_s, in.last_depth_s);
  d.pose_age_s = age(in.now_s, in.last_pose_s);
  if (!landing_) {
    SafetyReason land_reason = SafetyReason::Nominal;
    if (in.operator_stop) land_reason = SafetyReason::OperatorStop;
    else if (in.link_lost) land_reason = SafetyReason::LinkLost;
    else if (!(d.depth_age_s <= thresholds_.land_input_age_s) ||
             !(d.pose_age_s <= thresholds_.land_input_age_s))
      land_reason = SafetyReason::InputsLost;
    if (land_reason != SafetyReason::Nominal) {
      landing_ = true;
      landing_reason_ = land_reason;
    }
  }
  if (landing_) {
    d.mode = FlightMode::Land;
    d.reason = landing_reason_;
  } else if (!(d.depth_age_s <= thresholds_.hover_depth_age_s)) {
    d.mode = FlightMode::Hover;
    d.reason = SafetyReason::DepthStale;
  } else if (!(d.pose_age_s <= thresholds_.hover_pose_age_s)) {
    d.mode = FlightMode::Hover;
    d.reason = SafetyReason::PoseStale;
  } else if (!in.have_plan) {
    d.mode = FlightMode::Hover;
    d.reason = SafetyReason::NoPlan;
  } else if (in.planner_fallback) {
    d.mode = FlightMode::Fallback;
    d.reason = SafetyReason::PlannerFallback;
  } else {
    d.mode = FlightMode::Track;
    d.reason = SafetyReason::Nominal;
  }
  return d;
}

bebop::PilotingCommand piloting_for(const SafetyDecision& decision, const InputVector& u,
                                    const bebop::DroneLimits& limits) {
  if (decision.mode == FlightMode::Track || decision.mode == FlightMode::Fallback) {
    return bebop::PilotingCommand::from_input(u, limits);
  }
  return bebop::PilotingCommand::hover();
}

}  // namespace dodge::onboard
