// No heap after construction, bit-identical repeats, static storage.
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "support/allocation_counter.hpp"
#include "support/determinism.hpp"
#include "track_sim.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

// 10 s: two people crossing, 2 clutter points per frame, the camera panning; recorded up front
// so the measured loop only runs the tracker.
struct Recording {
  std::vector<DetectionList> frames;
  std::vector<PoseEstimate> poses;
};

Recording record(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::poisson_distribution<int> poisson(2.0);
  const Walker a{Vec3(3.0, 2.0, 0.85), Vec3(0.1, -0.8, 0.0)};
  const Walker b{Vec3(3.5, -2.0, 0.85), Vec3(-0.1, 0.9, 0.0)};
  Recording r;
  for (int f = 0; f < 600; ++f) {
    const double t = f * kFrameDt;
    const PoseEstimate pose = camera_pose(t, 0.3 * std::sin(0.5 * t));
    DetectionList dets;
    for (const Walker* w : {&a, &b})
      if (visible(w->at(t), pose)) dets.push_back(make_detection(t, w->at(t), w->size, pose, 0.2, 0.05, rng));
    const int n = poisson(rng);
    for (int c = 0; c < n && !dets.full(); ++c) {
      const Vec3 p_b(0.5 + 4.5 * uni(rng), -2.0 + 4.0 * uni(rng), -1.0 + 2.0 * uni(rng));
      dets.push_back(make_detection(t, pose.q_wb * p_b + pose.p_w, Vec3(0.3, 0.3, 0.3), pose, 0.0, 0.0, rng));
    }
    r.frames.push_back(dets);
    r.poses.push_back(pose);
  }
  return r;
}

}  // namespace

TEST_CASE("tracker update, predict and select allocate nothing") {
  const Recording rec = record(1);
  const CameraIntrinsics k = d435_intrinsics();
  static Tracker tracker;  // a core object can live in static storage
  tracker.reset();
  static PredictedTrackList all;
  PredictedObstacleList selected;
  int confirmed_frames = 0;
  long predicted = 0;
  REQUIRE_NO_ALLOCATIONS({
    for (std::size_t f = 0; f < rec.frames.size(); ++f) {
      tracker.update(rec.frames[f], rec.poses[f], k, kWidth, kHeight);
      tracker.predict(rec.poses[f].t_s, 25, 0.06, all);
      tracker.select_relevant(rec.poses[f].t_s, 25, 0.06, rec.poses[f].p_w, selected);
      predicted += all.size();
      if (tracker.info().num_confirmed > 0) ++confirmed_frames;
    }
  });
  REQUIRE(confirmed_frames > 300);
  REQUIRE(predicted > 300);
}

TEST_CASE("identical input gives bit-identical tracks and predictions") {
  const Recording rec = record(2);
  REQUIRE_DETERMINISTIC([&](ByteRecorder& out) {
    Tracker tracker;
    PredictedObstacleList selected;
    for (std::size_t f = 0; f < rec.frames.size(); ++f) {
      out.add(tracker.update(rec.frames[f], rec.poses[f], d435_intrinsics(), kWidth, kHeight));
      for (const Track& t : tracker.tracks()) {
        out.add(t.id);
        out.add(t.status);
        out.add(t.x);
        out.add(t.P);
        out.add(t.hit_history);
      }
      tracker.select_relevant(rec.poses[f].t_s + 0.01, 25, 0.06, rec.poses[f].p_w, selected);
      for (const PredictedObstacle& o : selected) {
        out.add(o.id);
        for (int k = 0; k <= o.num_stages; ++k) {
          out.add(o.p_w[k]);
          out.add(o.sigma_p_w[k]);
        }
      }
    }
  });
}
