// The tests behind the detector's design choices (DetectorParams comments): T_ho, the binning,
// ground removal. They print what they measure; run in the host Release build only.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>
#include <initializer_list>

#include "scenario.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

struct Score {
  int frames = 0, found = 0, false_obstacles = 0;
  double worst_height_rel = 0.0, worst_thickness_rel = 0.0;
};

// Noisy people on a reduced grid plus empty rooms, for one parameter set.
Score score(const DetectorParams& params, std::uint64_t seed = 77) {
  const CameraIntrinsics k = d435_848x480();
  auto detector = std::make_unique<UDepthDetector>(params);
  REQUIRE(detector->configuration_status() == Status::Ok);
  Score s;
  for (double range : {1.0, 2.0, 3.0, 4.0, 4.5, 5.0})
    for (double frac : {-1.0, 0.0, 0.7}) {
      sim::Scene scene;
      add_far_room(scene);
      const Placement place{range, frac * max_bearing_rad(k, 848, range)};
      add_person(scene, place);
      const auto frame = render_frame(scene, k, 848, 480, camera_pose(), true, seed);
      DetectionList out;
      REQUIRE(detector->detect(frame->image.view(), k, frame->pose, out) == Status::Ok);
      ++s.frames;
      const Detection* d = nearest_obstacle(out, place.center_w());
      if (d && (d->p_w - place.center_w()).head<2>().norm() < centre_tolerance(range)) {
        ++s.found;
        if (!d->cut.image_border())
          s.worst_height_rel = std::max(s.worst_height_rel,
                                        std::abs(d->size_w.z() / kPersonHeight - 1.0));
        s.worst_thickness_rel = std::max(s.worst_thickness_rel,
                                         std::abs(d->size_w.x() / (2 * kPersonRadius) - 1.0));
      }
      s.false_obstacles += count_obstacles(out) - (d ? 1 : 0);
    }
  for (double pitch : {-10.0, 0.0, 10.0}) {
    sim::Scene scene;
    add_far_room(scene);
    const auto frame = render_frame(scene, k, 848, 480, camera_pose(0, deg_to_rad(pitch), 0), true, 5);
    DetectionList out;
    REQUIRE(detector->detect(frame->image.view(), k, frame->pose, out) == Status::Ok);
    s.false_obstacles += count_obstacles(out);
  }
  return s;
}

// The same over several noise realisations (seeds of the renderer's noise), summed.
Score score_over_seeds(const DetectorParams& params, std::initializer_list<std::uint64_t> seeds) {
  Score total;
  for (std::uint64_t seed : seeds) {
    const Score s = score(params, seed);
    total.frames += s.frames;
    total.found += s.found;
    total.false_obstacles += s.false_obstacles;
    total.worst_height_rel = std::max(total.worst_height_rel, s.worst_height_rel);
    total.worst_thickness_rel = std::max(total.worst_thickness_rel, s.worst_thickness_rel);
  }
  return total;
}

void print(const char* what, double value, const Score& s) {
  std::printf("%-22s %5.2f: found %2d/%2d, false obstacles %d, worst |h| err %.2f, worst |l| err %.2f\n",
              what, value, s.found, s.frames, s.false_obstacles, s.worst_height_rel,
              s.worst_thickness_rel);
}

}  // namespace

TEST_CASE("T_ho choice: 0.4 m finds every person and nothing else", "[slow]") {
  // Measured: 0.2-0.6 m find all 18 and no false obstacle, 0.8 m misses 2; 0.4 m is the
  // middle of the working range.
  for (double t_ho : {0.2, 0.3, 0.4, 0.5, 0.6, 0.8}) {
    DetectorParams p;
    p.obstacle_height_threshold_m = t_ho;
    const Score s = score(p);
    print("T_ho", t_ho, s);
    if (t_ho == 0.4) {
      CHECK(s.found == s.frames);
      CHECK(s.false_obstacles == 0);
    }
    if (t_ho == 0.8) CHECK(s.found < s.frames);
  }
}

TEST_CASE("binning choice: uniform 0.1 m bins against bins growing with d^2", "[slow]") {
  DetectorParams uniform;
  const Score u = score(uniform);
  print("uniform bin (m)", uniform.bin_size_m, u);
  DetectorParams growing;
  growing.bin_growth_per_m = 0.01;
  const Score g = score(growing);
  print("d^2 growth (1/m)", growing.bin_growth_per_m, g);
  // 5 cm bins split a far person's noisy pixels below T_POI in some noise realisations, not
  // in all (measured over seeds 70-81: 0.1 m found all 18 in each, 0.05 m missed 1-2 in 8 of
  // the 12), so that comparison is over four seeds.
  DetectorParams fine;
  fine.bin_size_m = 0.05;
  const Score f = score_over_seeds(fine, {77, 78, 79, 80});
  print("uniform bin (m), 4x", fine.bin_size_m, f);
  const Score u4 = score_over_seeds(uniform, {77, 78, 79, 80});
  print("uniform bin (m), 4x", uniform.bin_size_m, u4);
  CHECK(u.found == u.frames);
  CHECK(u.false_obstacles == 0);
  CHECK(u4.found == u4.frames);
  CHECK(f.found < u4.found);
  CHECK(g.worst_thickness_rel >= u.worst_thickness_rel);
}

TEST_CASE("ground removal: the floor beside a person's feet stretches its box", "[slow]") {
  DetectorParams on;
  const Score with = score(on);
  print("ground removal on", 1, with);
  DetectorParams off;
  off.ground_removal = false;
  const Score without = score(off);
  print("ground removal off", 0, without);
  CHECK(with.found == with.frames);
  CHECK(with.worst_height_rel <= 0.2);
  CHECK(without.worst_thickness_rel > with.worst_thickness_rel);
}
