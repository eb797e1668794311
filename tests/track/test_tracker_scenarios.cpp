// Scenes with several people, clutter, missed frames, a panning camera and too many obstacles.
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "track_sim.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

struct CrossingResult {
  bool both_confirmed_before = false;
  bool kept = false;     // each person ends on the track it had before the crossing
  bool swapped = false;  // the two ids traded places
  double min_separation_m = 0.0;
};

// Two people crossing in front of the camera: A walks right to left, B left to right, headings
// within ±50° of the image's horizontal, speeds 0.8-1.6 m/s, passing each other 0.4-1.0 m apart
// (centre to centre: shoulder to shoulder at the closest) 3-4 m ahead, at t ≈ 2 s. Both are in
// view from 1.2 s before to 1 s after the closest approach. Detections have σ = 0.15 m; the
// farther person is not detected while the nearer one hides it from the camera (occlusion).
// Identities are taken 0.8 s before the closest approach and compared 1 s after it.
struct Crossing {
  Walker w[2];
  double t_closest = 0.0;
  double min_separation_m = 0.0;
};

Crossing make_crossing(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * uni(rng); };
  for (;;) {  // rejection sampling; the seeded rng keeps it reproducible
    Crossing c;
    const Vec3 meet(in(3.0, 4.0), in(-0.5, 0.5), 0.85);
    const double heading[2] = {deg_to_rad(-90.0 + in(-50.0, 50.0)), deg_to_rad(90.0 + in(-50.0, 50.0))};
    const double t_meet[2] = {2.0 + in(-0.6, 0.6), 2.0 + in(-0.6, 0.6)};
    for (int i = 0; i < 2; ++i) {
      const double speed = in(0.8, 1.6);
      c.w[i].v = speed * Vec3(std::cos(heading[i]), std::sin(heading[i]), 0.0);
      c.w[i].p0 = meet - c.w[i].v * t_meet[i];
      c.w[i].size = Vec3(in(0.3, 0.5), in(0.4, 0.6), in(1.5, 1.9));
    }
    const Vec3 dp = c.w[0].p0 - c.w[1].p0, dv = c.w[0].v - c.w[1].v;
    c.t_closest = -dp.dot(dv) / dv.squaredNorm();
    c.min_separation_m = (dp + dv * c.t_closest).head<2>().norm();
    if (c.min_separation_m < 0.4 || c.min_separation_m > 1.0) continue;
    if (c.t_closest < 1.6 || c.t_closest > 2.4) continue;
    bool in_view = true;
    for (double t = c.t_closest - 1.2; t <= c.t_closest + 1.0; t += 0.1)
      for (int i = 0; i < 2; ++i) in_view = in_view && visible(c.w[i].at(t), camera_pose(t));
    if (in_view) return c;
  }
}

CrossingResult run_crossing(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Crossing c = make_crossing(rng);
  const Walker* w = c.w;
  Tracker tracker;
  CrossingResult r;
  r.min_separation_m = c.min_separation_m;
  int id_before[2] = {-1, -1};
  const int f_before = static_cast<int>(std::lround((c.t_closest - 0.8) / kFrameDt));
  const int f_after = static_cast<int>(std::lround((c.t_closest + 1.0) / kFrameDt));
  int id_after[2] = {-1, -1};
  for (int f = 0; f <= f_after; ++f) {
    const double t = f * kFrameDt;
    const PoseEstimate pose = camera_pose(t);
    DetectionList dets;
    const Vec3 p[2] = {w[0].at(t), w[1].at(t)};
    const Vec3 rel0 = p[0] - pose.p_w, rel1 = p[1] - pose.p_w;
    const double bearing_gap = std::fabs(std::atan2(rel0.y(), rel0.x()) - std::atan2(rel1.y(), rel1.x()));
    const int nearer = rel0.head<2>().norm() < rel1.head<2>().norm() ? 0 : 1;
    const double half_widths = 0.5 * (w[0].size.y() + w[1].size.y());
    const bool occluded = bearing_gap < 0.8 * half_widths / (p[1 - nearer] - pose.p_w).head<2>().norm();
    for (int i = 0; i < 2; ++i) {
      if (occluded && i != nearer) continue;
      if (!visible(p[i], pose)) continue;
      dets.push_back(make_detection(t, p[i], w[i].size, pose, 0.15, 0.05, rng));
    }
    tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight);
    if (f == f_before || f == f_after) {
      int* ids = f == f_before ? id_before : id_after;
      for (int i = 0; i < 2; ++i) {
        const int k = nearest_confirmed(tracker.tracks(), p[i], 0.8);
        ids[i] = k >= 0 ? tracker.tracks()[k].id : -1;
      }
    }
  }
  r.both_confirmed_before = id_before[0] > 0 && id_before[1] > 0 && id_before[0] != id_before[1];
  r.kept = r.both_confirmed_before && id_after[0] == id_before[0] && id_after[1] == id_before[1];
  r.swapped = r.both_confirmed_before && id_after[0] == id_before[1] && id_after[1] == id_before[0];
  return r;
}

void check_crossings(int seeds, double required_fraction) {
  int kept = 0, swaps = 0, confirmed = 0, close = 0;  // close: passing closer than 0.6 m
  std::ostringstream lost;  // the seeds whose identities were not kept
  for (int seed = 1; seed <= seeds; ++seed) {
    const CrossingResult r = run_crossing(static_cast<std::uint64_t>(seed));
    confirmed += r.both_confirmed_before ? 1 : 0;
    kept += r.kept ? 1 : 0;
    swaps += r.swapped ? 1 : 0;
    close += r.min_separation_m < 0.6 ? 1 : 0;
    if (!r.kept)
      lost << " seed " << seed << " (swap " << r.swapped << ", closest " << r.min_separation_m
           << " m)";
  }
  INFO("crossings: " << seeds << " seeds, identities kept in " << kept << ", swaps " << swaps
       << ", both confirmed before " << confirmed << ", passing closer than 0.6 m " << close
       << "; not kept:" << lost.str());
  REQUIRE(confirmed == seeds);
  REQUIRE(kept >= required_fraction * seeds);
  // Most pairs must pass within 0.6 m (about a person's width, 0.5 m, apart), where the two
  // detections compete for the tracks, or the test proves little about identities.
  REQUIRE(close >= seeds / 2);
}

struct ClutterResult {
  int clutter_confirmed = 0;    // tracks born from clutter that became confirmed
  int clutter_births = 0;       // tracks born, minus one per person
  int stray_frames = 0;         // frames × confirmed tracks away from the person
  int people = 0;
  int people_confirmed_in_time = 0;
  double worst_confirm_delay_s = 0.0;
};

// Poisson clutter (mean 2 per frame) uniform in the view volume, random box sizes; every 5 s a
// person appears somewhere in the view and walks for 3 s, then vanishes.
ClutterResult run_clutter(double duration_s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::poisson_distribution<int> poisson(2.0);
  const CameraIntrinsics k = d435_intrinsics();
  Tracker tracker;
  ClutterResult r;
  std::map<int, bool> clutter_born;
  std::set<int> confirmed_ids, confirmed_clutter_ids;
  Walker person;
  double appear = -1.0, vanish = -1.0;
  bool confirmed_this_person = true;
  const int frames = static_cast<int>(duration_s / kFrameDt);
  for (int f = 0; f <= frames; ++f) {
    const double t = f * kFrameDt;
    const PoseEstimate pose = camera_pose(t);
    if (f % 300 == 30) {  // a new person, 3 s of walking
      appear = t;
      vanish = t + 3.0;
      const double heading = 2.0 * kPi * uni(rng);
      person.p0 = Vec3(2.0 + 2.0 * uni(rng), -1.0 + 2.0 * uni(rng), 0.85);
      person.v = (0.5 + uni(rng)) * Vec3(std::cos(heading), std::sin(heading), 0.0);
      person.p0 -= person.v * t;
      ++r.people;
      confirmed_this_person = false;
    }
    const bool person_present = t >= appear && t < vanish && visible(person.at(t), pose);
    DetectionList dets;
    if (person_present) dets.push_back(make_detection(t, person.at(t), person.size, pose, 0.2, 0.05, rng));
    const int n_clutter = poisson(rng);
    for (int c = 0; c < n_clutter && !dets.full(); ++c) {
      double depth = 0.0;
      do depth = 5.0 * std::cbrt(uni(rng)); while (depth < 0.5);  // uniform in the pyramid
      const double u = kWidth * uni(rng), v = kHeight * uni(rng);
      const Vec3 p_b(depth, -(u - k.cx) * depth / k.fx, -(v - k.cy) * depth / k.fy);
      const Vec3 p_w = pose.q_wb * p_b + pose.p_w;
      const Vec3 size(0.1 + 1.4 * uni(rng), 0.1 + 1.4 * uni(rng), 0.1 + 1.9 * uni(rng));
      dets.push_back(make_detection(t, p_w, size, pose, 0.0, 0.0, rng));
      dets.back().sigma_p_w = Mat3::Identity() * 0.04;
    }
    tracker.update(dets, pose, k, kWidth, kHeight);
    // A track is clutter unless it follows the person when it is confirmed (it may have been
    // born from a clutter point where the person then appeared: then it is the person's).
    for (const Track& track : tracker.tracks()) {
      if (track.frames == 1) clutter_born[track.id] = true;  // births, counted below
      if (!track.confirmed()) continue;
      if (confirmed_ids.insert(track.id).second &&
          !(person_present && (track.p_w() - person.at(t)).norm() < 1.0))
        confirmed_clutter_ids.insert(track.id);
      // Diagnostic: frames where a confirmed track is not near the person, who keeps walking
      // while undetected (a coasting track may follow it for max_coast_s).
      const bool person_recent = t >= appear && t < vanish + TrackerParams{}.max_coast_s + 0.2;
      if (!person_recent || (track.p_w() - person.at(t)).norm() > 1.5) ++r.stray_frames;
    }
    if (person_present && !confirmed_this_person) {
      if (nearest_confirmed(tracker.tracks(), person.at(t), 0.8) >= 0) {
        confirmed_this_person = true;
        r.worst_confirm_delay_s = std::fmax(r.worst_confirm_delay_s, t - appear);
        if (t - appear <= 0.2 + 1e-9) ++r.people_confirmed_in_time;
      }
    }
  }
  r.clutter_confirmed = static_cast<int>(confirmed_clutter_ids.size());
  r.clutter_births = static_cast<int>(clutter_born.size()) - r.people;
  return r;
}

// A person 3 m ahead walking across the view; the detector misses frames [miss_from, miss_to).
int walk_with_gap(int miss_from, int miss_to, int frames, int* id_before, bool* coasting_seen) {
  std::mt19937_64 rng(11);
  Tracker tracker;
  const Walker w{Vec3(3.0, 1.0, 0.85), Vec3(0.0, -1.0, 0.0)};
  *coasting_seen = false;
  for (int f = 0; f <= frames; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    if (f < miss_from || f >= miss_to)
      dets.push_back(make_detection(t, w.at(t), w.size, camera_pose(t), 0.1, 0.03, rng));
    tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight);
    if (f == miss_from - 1) *id_before = tracker.tracks()[0].id;
    if (f == miss_to - 1 && tracker.tracks().size() == 1)
      *coasting_seen = tracker.tracks()[0].status == TrackStatus::Coasting;
  }
  const int i = nearest_confirmed(tracker.tracks(), w.at(frames * kFrameDt), 0.5);
  return i >= 0 ? tracker.tracks()[i].id : -1;
}

}  // namespace

TEST_CASE("tracker keeps identities when two people cross (10 seeds)") {
  check_crossings(10, 0.9);
}

TEST_CASE("tracker keeps identities when two people cross (100 seeds)", "[slow]") {
  check_crossings(100, 0.95);
}

TEST_CASE("clutter is never confirmed and a real person is confirmed within 0.2 s (10 s)") {
  const ClutterResult r = run_clutter(10.0, 21);
  INFO("clutter 10 s: clutter births " << r.clutter_births << ", confirmed " << r.clutter_confirmed
       << ", stray track-frames " << r.stray_frames << ", people " << r.people
       << ", confirmed within 0.2 s " << r.people_confirmed_in_time << ", worst delay "
       << r.worst_confirm_delay_s << " s");
  REQUIRE(r.clutter_births > 1000);
  REQUIRE(r.clutter_confirmed == 0);
  REQUIRE(r.stray_frames == 0);
  REQUIRE(r.people == 2);
  REQUIRE(r.people_confirmed_in_time == r.people);
}

TEST_CASE("clutter over 60 s is never confirmed", "[slow]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ClutterResult r = run_clutter(60.0, seed);
    INFO("clutter 60 s seed " << seed << ": clutter births " << r.clutter_births << ", confirmed "
         << r.clutter_confirmed << ", stray track-frames " << r.stray_frames
         << ", people " << r.people << ", confirmed within 0.2 s " << r.people_confirmed_in_time
         << ", worst delay " << r.worst_confirm_delay_s << " s");
    REQUIRE(r.clutter_births > 6000);
    REQUIRE(r.clutter_confirmed == 0);
    REQUIRE(r.stray_frames < 60);  // < 1 s of a stale track in 60 s
    REQUIRE(r.people == 12);
    REQUIRE(r.people_confirmed_in_time == r.people);
  }
}

TEST_CASE("a person missed for 10 consecutive frames keeps the same track") {
  int id_before = -1;
  bool coasting = false;
  const int id_after = walk_with_gap(60, 70, 100, &id_before, &coasting);
  REQUIRE(id_before > 0);
  REQUIRE(coasting);
  REQUIRE(id_after == id_before);
}

TEST_CASE("an unmatched track inside the view is dropped sooner than one outside it") {
  TrackerParams params;  // 0.5 s in view, 2.0 s out of view
  for (const bool leaves_view : {false, true}) {
    std::mt19937_64 rng(13);
    Tracker tracker(params);
    double deleted_after = -1.0;
    const Vec3 p(3.0, 0.0, 0.85);
    for (int f = 0; f <= 180; ++f) {
      const double t = f * kFrameDt;
      // After 1 s the detector stops seeing the person; in the second run the camera also
      // turns away (90°), so the track is predicted outside the view.
      const double yaw = (leaves_view && t >= 1.0) ? deg_to_rad(90.0) : 0.0;
      DetectionList dets;
      if (t < 1.0) dets.push_back(make_detection(t, p, Vec3(0.4, 0.5, 1.7), camera_pose(t, yaw), 0.05, 0.02, rng));
      tracker.update(dets, camera_pose(t, yaw), d435_intrinsics(), kWidth, kHeight);
      if (deleted_after < 0.0 && t >= 1.0 && tracker.tracks().empty()) deleted_after = t - (1.0 - kFrameDt);
    }
    INFO("leaves view: " << leaves_view << ", deleted " << deleted_after << " s after the last match");
    if (leaves_view) {
      REQUIRE(deleted_after > params.max_coast_s - 1e-9);
      REQUIRE(deleted_after < params.max_coast_s + 2.0 * kFrameDt);
    } else {
      REQUIRE(deleted_after > params.max_coast_in_fov_s - 1e-9);
      REQUIRE(deleted_after < params.max_coast_in_fov_s + 2.0 * kFrameDt);
    }
  }
}

TEST_CASE("a person out of the view for 0.8 s and back keeps the same track") {
  std::mt19937_64 rng(17);
  Tracker tracker;
  const Walker w{Vec3(3.0, 0.8, 0.85), Vec3(0.0, -0.8, 0.0)};
  int id_before = -1;
  bool coasted_outside = false;
  for (int f = 0; f <= 180; ++f) {
    const double t = f * kFrameDt;
    // The MAV yaws 80° to the left for 0.8 s (t in [1.0, 1.8)), then back.
    const double yaw = (t >= 1.0 && t < 1.8) ? deg_to_rad(80.0) : 0.0;
    const PoseEstimate pose = camera_pose(t, yaw);
    DetectionList dets;
    if (visible(w.at(t), pose)) dets.push_back(make_detection(t, w.at(t), w.size, pose, 0.1, 0.03, rng));
    tracker.update(dets, pose, d435_intrinsics(), kWidth, kHeight);
    if (f == 59) id_before = tracker.tracks()[0].id;
    if (t > 1.5 && t < 1.8) {
      REQUIRE(dets.empty());
      REQUIRE(tracker.tracks().size() == 1);
      coasted_outside = tracker.tracks()[0].status == TrackStatus::Coasting;
    }
  }
  REQUIRE(id_before > 0);
  REQUIRE(coasted_outside);
  const int i = nearest_confirmed(tracker.tracks(), w.at(3.0), 0.5);
  REQUIRE(i >= 0);
  REQUIRE(tracker.tracks()[i].id == id_before);
  REQUIRE(tracker.tracks().size() == 1);
}

TEST_CASE("coasting predictions' covariance grows and shrinks again when re-detected") {
  std::mt19937_64 rng(19);
  Tracker tracker;
  const Walker w{Vec3(3.0, 1.0, 0.85), Vec3(0.0, -1.0, 0.0)};
  double trace_prev = 0.0;
  for (int f = 0; f <= 120; ++f) {
    const double t = f * kFrameDt;
    DetectionList dets;
    const bool missed = f >= 60 && f < 84;  // 0.4 s occluded (in view)
    if (!missed) dets.push_back(make_detection(t, w.at(t), w.size, camera_pose(t), 0.1, 0.03, rng));
    tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight);
    PredictedTrackList all;
    REQUIRE(tracker.predict(t, 25, 0.06, all) == Status::Ok);
    if (f < 60) continue;
    REQUIRE(all.size() == 1);
    const double trace = all[0].sigma_p_w[0].trace();
    if (missed && f > 60) REQUIRE(trace > trace_prev);  // grows while coasting
    if (f == 84) REQUIRE(trace < trace_prev);           // shrinks at the first match
    // Coasting from the first miss until reacquire_hits consecutive matches.
    REQUIRE(all[0].coasting == (f >= 60 && f < 84 + tracker.params().reacquire_hits - 1));
    trace_prev = trace;
  }
}

TEST_CASE("40 simultaneous people with capacity 32: CapacityExceeded, the 32 closest kept") {
  // 40 standing people 1.0-4.9 m from the camera (0.1 m apart in range, spread in bearing).
  Vec3 people[40];
  for (int i = 0; i < 40; ++i) {
    const double range = 1.0 + 0.1 * i;
    const double bearing = deg_to_rad(-35.0 + 70.0 * ((i * 7) % 40) / 39.0);
    people[i] = Vec3(range * std::cos(bearing), range * std::sin(bearing), 0.85);
  }
  const Vec3 camera = camera_pose(0.0).p_w;
  std::mt19937_64 rng(23);
  for (const bool far_first : {true, false}) {
    Tracker tracker;
    Status last = Status::Ok;
    bool exceeded = false;
    for (int f = 0; f < 20; ++f) {
      const double t = f * kFrameDt;
      // One frame holds at most 32 detections: alternate the 32 farthest and the 32 closest.
      const bool far = (f % 2 == 0) == far_first;
      DetectionList dets;
      for (int i = far ? 8 : 0; i < (far ? 40 : 32); ++i)
        dets.push_back(make_detection(t, people[i], Vec3(0.3, 0.4, 1.7), camera_pose(t), 0.0, 0.0, rng));
      last = tracker.update(dets, camera_pose(t), d435_intrinsics(), kWidth, kHeight);
      exceeded = exceeded || last == Status::CapacityExceeded;
      REQUIRE((last == Status::Ok || last == Status::CapacityExceeded));
      REQUIRE(tracker.tracks().size() <= kMaxTracks);
    }
    REQUIRE(exceeded);
    // One more frame of the 32 farthest: the 8 farthest are not tracked.
    DetectionList far_set;
    const double t_end = 20 * kFrameDt;
    for (int i = 8; i < 40; ++i)
      far_set.push_back(make_detection(t_end, people[i], Vec3(0.3, 0.4, 1.7), camera_pose(t_end), 0.0, 0.0, rng));
    REQUIRE(tracker.update(far_set, camera_pose(t_end), d435_intrinsics(), kWidth, kHeight) ==
            Status::CapacityExceeded);
    REQUIRE(tracker.info().num_births_rejected == 8);
    REQUIRE(tracker.info().num_evicted == 0);
    REQUIRE(tracker.tracks().size() == kMaxTracks);
    // The 32 closest are kept, each on its own person, ids unique and increasing.
    bool kept[40] = {};
    for (int k = 0; k < tracker.tracks().size(); ++k) {
      const Track& track = tracker.tracks()[k];
      if (k > 0) REQUIRE(track.id > tracker.tracks()[k - 1].id);
      int who = -1;
      for (int i = 0; i < 40; ++i)
        if ((track.p_w() - people[i]).norm() < 0.05) who = i;
      REQUIRE(who >= 0);
      REQUIRE_FALSE(kept[who]);
      kept[who] = true;
      REQUIRE(track.P.allFinite());
      REQUIRE((track.P - track.P.transpose()).norm() == 0.0);
    }
    for (int i = 0; i < 32; ++i) REQUIRE(kept[i]);
    REQUIRE((people[31] - camera).norm() < (people[32] - camera).norm());
  }
}
