// The executive's safety policy with simulated stale inputs, link loss, operator stop and
// planner fallback. Time is injected: nothing here sleeps.
#include <catch2/catch.hpp>

#include <cmath>

#include "safety/safety_policy.hpp"
#include "support/allocation_counter.hpp"

using namespace dodge::onboard;

namespace {

// Fresh depth and pose, a plan, the link up, at t = 10 s.
SafetyInputs nominal() {
  SafetyInputs in;
  in.now_s = 10.0;
  in.last_depth_s = 10.0 - 0.017;
  in.last_pose_s = 10.0 - 0.005;
  in.have_plan = true;
  return in;
}

}  // namespace

TEST_CASE("fresh inputs and a plan: the planner's command") {
  SafetyPolicy policy;
  const SafetyDecision d = policy.decide(nominal());
  CHECK(d.mode == FlightMode::Track);
  CHECK(d.reason == SafetyReason::Nominal);
  CHECK(d.depth_age_s == Approx(0.017));
  CHECK_FALSE(policy.landing());
}

TEST_CASE("depth older than 100 ms or pose older than 200 ms: hover, and back when fresh") {
  SafetyPolicy policy;
  SafetyInputs in = nominal();
  SECTION("depth") {
    in.last_depth_s = in.now_s - 0.100;
    CHECK(policy.decide(in).mode == FlightMode::Track);  // the bound itself is still fresh
    in.last_depth_s = in.now_s - 0.101;
    const SafetyDecision d = policy.decide(in);
    CHECK(d.mode == FlightMode::Hover);
    CHECK(d.reason == SafetyReason::DepthStale);
    in.last_depth_s = in.now_s - 0.999;
    CHECK(policy.decide(in).mode == FlightMode::Hover);
  }
  SECTION("pose") {
    in.last_pose_s = in.now_s - 0.200;
    CHECK(policy.decide(in).mode == FlightMode::Track);
    in.last_pose_s = in.now_s - 0.201;
    const SafetyDecision d = policy.decide(in);
    CHECK(d.mode == FlightMode::Hover);
    CHECK(d.reason == SafetyReason::PoseStale);
  }
  in = nominal();
  CHECK(policy.decide(in).mode == FlightMode::Track);  // hover is not latched
  CHECK_FALSE(policy.landing());
}

TEST_CASE("inputs older than 1 s: land, and landing latches") {
  SafetyPolicy policy;
  SafetyInputs in = nominal();
  SECTION("depth lost") { in.last_depth_s = in.now_s - 1.001; }
  SECTION("pose lost") { in.last_pose_s = in.now_s - 1.5; }
  SECTION("never received") { in.last_pose_s = -1e300; }
  SECTION("a corrupt time") { in.last_depth_s = std::nan(""); }
  const SafetyDecision d = policy.decide(in);
  CHECK(d.mode == FlightMode::Land);
  CHECK(d.reason == SafetyReason::InputsLost);
  // Inputs come back: still landing.
  const SafetyDecision after = policy.decide(nominal());
  CHECK(after.mode == FlightMode::Land);
  CHECK(after.reason == SafetyReason::InputsLost);
  CHECK(policy.landing());
}

TEST_CASE("a stream going stale steps through hover to land at the thresholds") {
  SafetyPolicy policy;
  const double last = 100.0;
  FlightMode previous = FlightMode::Track;
  double hover_at = -1, land_at = -1;
  for (int ms = 0; ms <= 1500; ms += 10) {
    SafetyInputs in;
    in.now_s = last + ms * 1e-3;
    in.last_depth_s = last;
    in.last_pose_s = in.now_s;  // the pose keeps coming
    in.have_plan = true;
    const FlightMode m = policy.decide(in).mode;
    if (m == FlightMode::Hover && previous == FlightMode::Track) hover_at = ms;
    if (m == FlightMode::Land && previous != FlightMode::Land) land_at = ms;
    previous = m;
  }
  CHECK(hover_at == 110);
  CHECK(land_at == 1010);
}

TEST_CASE("link lost or operator stop: land") {
  SafetyPolicy policy;
  SafetyInputs in = nominal();
  SECTION("link") {
    in.link_lost = true;
    CHECK(policy.decide(in).reason == SafetyReason::LinkLost);
  }
  SECTION("operator") {
    in.operator_stop = true;
    CHECK(policy.decide(in).reason == SafetyReason::OperatorStop);
  }
  CHECK(policy.decide(nominal()).mode == FlightMode::Land);
}

TEST_CASE("planner fallback: the fallback command; no plan: hover") {
  SafetyPolicy policy;
  SafetyInputs in = nominal();
  in.planner_fallback = true;
  SafetyDecision d = policy.decide(in);
  CHECK(d.mode == FlightMode::Fallback);
  CHECK(d.reason == SafetyReason::PlannerFallback);
  in = nominal();
  in.have_plan = false;
  d = policy.decide(in);
  CHECK(d.mode == FlightMode::Hover);
  CHECK(d.reason == SafetyReason::NoPlan);
  // Stale inputs win over a fallback plan.
  in = nominal();
  in.planner_fallback = true;
  in.last_depth_s = in.now_s - 0.3;
  CHECK(policy.decide(in).mode == FlightMode::Hover);
}

TEST_CASE("the command for each decision is bounded whatever the planner says") {
  const dodge::bebop::DroneLimits limits{12.0, 1.0, 90.0};
  dodge::InputVector u;
  u << 0.1, -0.1, 0.5, 0.3;
  SafetyDecision d;
  d.mode = FlightMode::Track;
  CHECK(piloting_for(d, u, limits).args().flag == 1);
  d.mode = FlightMode::Fallback;
  CHECK(piloting_for(d, u, limits).args().roll == 48);
  d.mode = FlightMode::Hover;
  CHECK(piloting_for(d, u, limits).is_hover());
  d.mode = FlightMode::Land;
  CHECK(piloting_for(d, u, limits).is_hover());
  // Out of bounds and non-finite planner output.
  d.mode = FlightMode::Track;
  u << 10.0, -10.0, 1e9, -1e9;
  const auto a = piloting_for(d, u, limits).args();
  CHECK((a.roll == 100 && a.pitch == -100 && a.gaz == 100 && a.yaw == 100));
  u << INFINITY, 0, 0, 0;
  CHECK(piloting_for(d, u, limits).is_hover());
}

TEST_CASE("deciding allocates nothing") {
  SafetyPolicy policy;
  const dodge::bebop::DroneLimits limits;
  SafetyInputs in = nominal();
  int tracked = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (int i = 0; i < 1000; ++i) {
      in.now_s += 0.06;
      in.last_depth_s = in.now_s - 0.01;
      in.last_pose_s = in.now_s - 0.01;
      const SafetyDecision d = policy.decide(in);
      tracked += piloting_for(d, dodge::InputVector::Zero(), limits).args().flag;
    }
  });
  CHECK(tracked == 1000);
}
