// Accuracy of the detector on rendered people: the range x bearing grid.
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>

#include "scenario.hpp"

using namespace dodge;
using namespace dodge::test;

namespace {

struct GridResult {
  int frames = 0, detected = 0;
  int within_centre = 0, within_size = 0;
  double max_err[12]{};  // per range index
  double sum_err[12]{};
  int n_err[12]{};
  double worst_tol_ratio = 0.0;
  double worst_size[3]{-1, -1, -1};
  double best_size[3]{1, 1, 1};
  void print(const char* what) const {
    std::printf("%s: %d/%d detected, worst err/tol %.2f, size rel err l [%.2f %.2f] w [%.2f %.2f] h [%.2f %.2f]\n",
                what, detected, frames, worst_tol_ratio, best_size[0], worst_size[0], best_size[1],
                worst_size[1], best_size[2], worst_size[2]);
  }
};

// Returns the detection for one person, printing when verbose.
void run_cell(UDepthDetector& detector, const CameraIntrinsics& k, int w, int h, double range,
              double bearing, bool noisy, unsigned long seed, bool verbose, GridResult& res,
              int range_index, bool check_exact) {
  sim::Scene scene;
  add_far_room(scene);
  const Placement place{range, bearing};
  add_person(scene, place);
  const auto frame = render_frame(scene, k, w, h, camera_pose(), noisy, seed);
  DetectionList out;
  REQUIRE(detector.detect(frame->image.view(), k, frame->pose, out) == Status::Ok);
  ++res.frames;
  const Vec3 truth = place.center_w();
  const Detection* d = nearest_obstacle(out, truth);
  INFO("range " << range << " bearing " << rad_to_deg(bearing) << " detections " << out.size());
  if (!d || (d->p_w - truth).head<2>().norm() > 1.0) {
    if (verbose) std::printf("r %.1f b %6.1f MISSED (%d detections)\n", range, rad_to_deg(bearing), out.size());
    if (check_exact) FAIL_CHECK("not detected");
    return;
  }
  ++res.detected;
  const double tol = centre_tolerance(range);
  // Vertical position and height are measurable only when the person is wholly in the image.
  const bool whole = !d->cut.image_border();
  const double err_xy = (d->p_w - truth).head<2>().norm();
  const double err = whole ? (d->p_w - truth).norm() : err_xy;
  res.max_err[range_index] = std::max(res.max_err[range_index], err);
  res.sum_err[range_index] += err;
  ++res.n_err[range_index];
  const Vec3 size_true(2 * kPersonRadius, 2 * kPersonRadius, kPersonHeight);
  const Vec3 rel = (d->size_w - size_true).cwiseQuotient(size_true).cwiseAbs();
  const bool size_ok = rel.x() <= 0.2 && rel.y() <= 0.2 && (!whole || rel.z() <= 0.2);
  res.worst_tol_ratio = std::max(res.worst_tol_ratio, err / tol);
  for (int a = 0; a < 3; ++a)
    if (a < 2 || whole) res.worst_size[a] = std::max(res.worst_size[a], (d->size_w[a] - size_true[a]) / size_true[a]), res.best_size[a] = std::min(res.best_size[a], (d->size_w[a] - size_true[a]) / size_true[a]);
  res.within_centre += err <= tol ? 1 : 0;
  res.within_size += size_ok ? 1 : 0;
  if (verbose)
    std::printf("r %.1f b %6.1f err %.3f (xy %.3f) tol %.3f  p (%.2f %.2f %.2f) s (%.2f %.2f %.2f) %s%s\n",
                range, rad_to_deg(bearing), err, err_xy, tol, d->p_w.x(), d->p_w.y(), d->p_w.z(),
                d->size_w.x(), d->size_w.y(), d->size_w.z(), whole ? "" : "[border]",
                d->structure ? "[structure]" : "");
  if (check_exact) {
    CHECK(err <= tol);
    CHECK(rel.x() <= 0.2);
    CHECK(rel.y() <= 0.2);
    if (whole) CHECK(rel.z() <= 0.2);
    CHECK_FALSE(d->structure);
  }
}

void run_grid(int w, int h, const CameraIntrinsics& k, const double* ranges, int n_ranges,
              const double* bearing_fractions, int n_bearings, bool noisy, int seeds,
              bool verbose, GridResult& res) {
  DetectorParams params;
  if (const char* q = std::getenv("BACKQ")) params.back_quantile = std::atof(q);
  if (const char* q = std::getenv("FRONTQ")) params.front_quantile = std::atof(q);
  auto detector = std::make_unique<UDepthDetector>(params);
  REQUIRE(detector->configuration_status() == Status::Ok);
  for (int i = 0; i < n_ranges; ++i)
    for (int j = 0; j < n_bearings; ++j)
      for (int s = 0; s < seeds; ++s)
        run_cell(*detector, k, w, h, ranges[i], bearing_fractions[j] * max_bearing_rad(k, w, ranges[i]),
                 noisy, 100 + 17 * i + 5 * j + s, verbose, res, i, !noisy);
}

const double kAllRanges[] = {1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0};
const double kAllBearings[] = {-1.0, -0.66, -0.33, 0.0, 0.33, 0.66, 1.0};

}  // namespace

TEST_CASE("a noise-free person is found at every range and bearing of a reduced grid") {
  const double ranges[] = {1.0, 2.5, 4.0, 5.0};
  const double bearings[] = {-1.0, 0.0, 0.5};
  GridResult res;
  run_grid(848, 480, d435_848x480(), ranges, 4, bearings, 3, false, 1, false, res);
  CHECK(res.detected == res.frames);
}

TEST_CASE("a noise-free person is found on the full grid, 848x480 and 640x480", "[slow]") {
  GridResult res848, res640;
  run_grid(848, 480, d435_848x480(), kAllRanges, 9, kAllBearings, 7, false, 1, false, res848);
  run_grid(640, 480, d435_640x480(), kAllRanges, 9, kAllBearings, 7, false, 1, false, res640);
  CHECK(res848.detected == res848.frames);
  CHECK(res640.detected == res640.frames);
}

TEST_CASE("with D435 noise the recall over the grid is at least 95 %", "[slow]") {
  GridResult res;
  run_grid(848, 480, d435_848x480(), kAllRanges, 9, kAllBearings, 7, true, 3, false, res);
  std::printf("noisy grid 848x480: recall %d / %d, centre within bound %d, sizes within 20%% %d\n",
              res.detected, res.frames, res.within_centre, res.within_size);
  std::printf("range  mean_err  max_err  (m; 3-D where the person is whole, else horizontal)\n");
  for (int i = 0; i < 9; ++i)
    if (res.n_err[i] > 0)
      std::printf("%4.1f   %.3f     %.3f\n", kAllRanges[i], res.sum_err[i] / res.n_err[i], res.max_err[i]);
  CHECK(res.detected >= 0.95 * res.frames);
}

TEST_CASE("with D435 noise a reduced grid keeps its recall", "[property]") {
  const double ranges[] = {1.5, 3.0, 5.0};
  const double bearings[] = {-0.5, 0.0, 1.0};
  GridResult res;
  run_grid(848, 480, d435_848x480(), ranges, 3, bearings, 3, true, 1, false, res);
  CHECK(res.detected >= res.frames - 1);
}

TEST_CASE("detector accuracy table (VERBOSE=1 prints every cell)", "[slow][report]") {
  GridResult res;
  const bool verbose = std::getenv("VERBOSE") != nullptr;
  run_grid(848, 480, d435_848x480(), kAllRanges, 9, kAllBearings, 7, false, 1, verbose, res);
  res.print("exact");
  GridResult noisy;
  run_grid(848, 480, d435_848x480(), kAllRanges, 9, kAllBearings, 7, true, 1, verbose, noisy);
  noisy.print("noisy");
}
