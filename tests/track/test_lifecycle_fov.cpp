// Life cycle (lifecycle.hpp) and the field-of-view and occlusion tests (field_of_view.hpp).
#include <catch2/catch.hpp>

#include "track_sim.hpp"
#include "dodge/track/lifecycle.hpp"

using namespace dodge;
using namespace dodge::test;

TEST_CASE("recent_hits counts matched frames in the window") {
  REQUIRE(recent_hits(0u, 10) == 0);
  REQUIRE(recent_hits(0xFFFFFFFFu, 10) == 10);
  REQUIRE(recent_hits(0xFFFFFFFFu, 32) == 32);
  REQUIRE(recent_hits(0b1011u, 3) == 2);
  REQUIRE(recent_hits(0b1011u, 4) == 3);
}

TEST_CASE("a tentative track is confirmed after M of the last N frames") {
  TrackerParams params;  // M = 8 of N = 10
  Track t;
  lifecycle_birth(5, 0.0, 0.0, t);
  REQUIRE(t.status == TrackStatus::Tentative);
  // hit (birth), miss, then hits: 8 hits after 9 frames.
  lifecycle_frame(false, true, kFrameDt, kFrameDt, params, t);
  REQUIRE_FALSE(lifecycle_expired(t, params));
  for (int f = 2; f <= 8; ++f) {
    lifecycle_frame(true, true, f * kFrameDt, kFrameDt, params, t);
    REQUIRE(t.status == (f == 8 ? TrackStatus::Confirmed : TrackStatus::Tentative));
  }
  REQUIRE(t.hits == 8);
  REQUIRE(t.frames == 9);
}

TEST_CASE("a tentative track dies as soon as it cannot reach M of N") {
  TrackerParams params;  // N − M = 2 misses allowed in a row
  Track t;
  lifecycle_birth(5, 0.0, 0.0, t);
  lifecycle_frame(false, true, 1 * kFrameDt, kFrameDt, params, t);
  lifecycle_frame(false, true, 2 * kFrameDt, kFrameDt, params, t);
  REQUIRE_FALSE(lifecycle_expired(t, params));
  lifecycle_frame(false, true, 3 * kFrameDt, kFrameDt, params, t);
  REQUIRE(lifecycle_expired(t, params));
  SECTION("or when it lingers unconfirmed for 3 N frames") {
    Track u;
    lifecycle_birth(6, 0.0, 0.0, u);
    for (int f = 1; f <= 3 * params.confirm_window; ++f)
      lifecycle_frame(f % 3 == 0, true, f * kFrameDt, kFrameDt, params, u);  // 1 hit in 3
    REQUIRE(u.status == TrackStatus::Tentative);
    REQUIRE(lifecycle_expired(u, params));
  }
}

TEST_CASE("a confirmed track coasts, is re-acquired after consecutive matches, and expires") {
  TrackerParams params;
  Track t;
  lifecycle_birth(1, 0.0, 0.0, t);
  t.status = TrackStatus::Confirmed;
  lifecycle_frame(false, false, 0.1, 0.1, params, t);
  REQUIRE(t.status == TrackStatus::Coasting);
  REQUIRE(t.unmatched_s == Approx(0.1));
  REQUIRE(t.unmatched_in_fov_s == 0.0);
  lifecycle_frame(true, false, 0.2, 0.1, params, t);  // one match: not yet re-acquired
  REQUIRE(t.status == TrackStatus::Coasting);
  REQUIRE(t.unmatched_s == Approx(0.1));               // held
  for (int k = 1; k < params.reacquire_hits; ++k) lifecycle_frame(true, false, 0.2 + 0.1 * k, 0.1, params, t);
  REQUIRE(t.status == TrackStatus::Confirmed);
  REQUIRE(t.unmatched_s == 0.0);
  // Outside the view it lives max_coast_s; inside, max_coast_in_fov_s.
  Track out = t, in = t;
  double s = 0.0;
  while (!lifecycle_expired(out, params)) {
    s += kFrameDt;
    lifecycle_frame(false, false, 1.0 + s, kFrameDt, params, out);
  }
  REQUIRE(s == Approx(params.max_coast_s).margin(kFrameDt));
  s = 0.0;
  while (!lifecycle_expired(in, params)) {
    s += kFrameDt;
    lifecycle_frame(false, true, 1.0 + s, kFrameDt, params, in);
  }
  REQUIRE(s == Approx(params.max_coast_in_fov_s).margin(kFrameDt));
}

TEST_CASE("a person who leaves the view is kept for the planner until the MAV can pass it") {
  // The lab's MAV loses a walker below or beside its FOV 1.5-2 s before it reaches the walker's
  // path (lab_two_walkers seeds 65, 92): the default keeps such a track at least that long,
  // while a track predicted inside the view but not seen still goes after max_coast_in_fov_s.
  TrackerParams params;
  Track t;
  lifecycle_birth(1, 0.0, 0.0, t);
  t.status = TrackStatus::Confirmed;
  Track out = t, in = t;
  double s = 0.0;
  while (s < 1.9) {
    s += kFrameDt;
    lifecycle_frame(false, false, s, kFrameDt, params, out);
    REQUIRE_FALSE(lifecycle_expired(out, params));
  }
  REQUIRE(out.status == TrackStatus::Coasting);
  s = 0.0;
  while (!lifecycle_expired(in, params)) {
    s += kFrameDt;
    lifecycle_frame(false, true, s, kFrameDt, params, in);
  }
  REQUIRE(s < 1.0);
}

TEST_CASE("field of view: inside the pyramid and the range, in the conventions of docs/design.md") {
  TrackerParams params;
  const CameraView view = make_camera_view(camera_pose(0.0), d435_intrinsics(), kWidth, kHeight);
  REQUIRE(in_field_of_view(Vec3(3.0, 0.0, 1.0), view, params));
  REQUIRE(in_field_of_view(Vec3(3.0, 2.5, 1.0), view, params));        // 39.8° left < 43.5°
  REQUIRE_FALSE(in_field_of_view(Vec3(3.0, 3.2, 1.0), view, params));  // 46.8° left
  REQUIRE_FALSE(in_field_of_view(Vec3(3.0, 0.0, 3.0), view, params));  // 33.7° up > 29°
  REQUIRE_FALSE(in_field_of_view(Vec3(-3.0, 0.0, 1.0), view, params)); // behind
  REQUIRE_FALSE(in_field_of_view(Vec3(5.5, 0.0, 1.0), view, params));  // beyond 5 m
  REQUIRE_FALSE(in_field_of_view(Vec3(0.2, 0.0, 1.0), view, params));  // closer than 0.3 m
  const CameraView left = make_camera_view(camera_pose(0.0, deg_to_rad(90.0)), d435_intrinsics(), kWidth, kHeight);
  REQUIRE(in_field_of_view(Vec3(0.0, 3.0, 1.0), left, params));
  REQUIRE_FALSE(in_field_of_view(Vec3(3.0, 0.0, 1.0), left, params));
}

TEST_CASE("a nearer box hides a farther one behind it") {
  const CameraView view = make_camera_view(camera_pose(0.0), d435_intrinsics(), kWidth, kHeight);
  REQUIRE(occludes(Vec3(2.0, 0.0, 1.0), 0.25, Vec3(4.0, 0.1, 1.0), 0.25, view));
  REQUIRE_FALSE(occludes(Vec3(4.0, 0.1, 1.0), 0.25, Vec3(2.0, 0.0, 1.0), 0.25, view));  // farther
  REQUIRE_FALSE(occludes(Vec3(2.0, 0.0, 1.0), 0.25, Vec3(4.0, 1.5, 1.0), 0.25, view));  // beside
}
