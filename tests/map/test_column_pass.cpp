// The helpers of the static map's pixel passes (column_pass.hpp): runs of rows in one slab give
// every row exactly the per-row formula's slab, with few evaluations of it; and slab_of's
// boundaries (through slab_mask) are floor((z - floor) / h)'s.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "dodge/map/column_pass.hpp"
#include "dodge/map/static_map.hpp"

using namespace dodge;

namespace {

// The slab formula of StaticMap::slab_of as written with floor.
int reference_slab(double z_m, double floor_m, double h) {
  const double k = std::floor((z_m - floor_m) / h);
  if (!(k > 0.0)) return 0;
  return k >= kStaticMapSlabs - 1 ? kStaticMapSlabs - 1 : static_cast<int>(k);
}

struct Line {
  double z_top, v_top, dz_dv, z_lo, z_hi;  // z(v) = z_top + (v - v_top) dz_dv within [z_lo, z_hi]
  double z_at(int v) const {
    return std::fmax(z_lo, std::fmin(z_top + (v - v_top) * dz_dv, z_hi));
  }
};

// Walks rows first..last run by run; every row's slab must be its run's. Returns the number of
// exact evaluations (slab_at calls) the walk made.
int walk(const Line& line, double z0_predicted, int first, int last, double floor_m, double h,
         int* changes) {
  int calls = 0;
  auto slab_at = [&](int v) {
    ++calls;
    return reference_slab(line.z_at(v), floor_m, h);
  };
  *changes = 0;
  int previous = -1;
  for (int v = first; v <= last;) {
    const int slab = slab_at(v);
    const int end = map_detail::slab_run_end(v, slab, z0_predicted, line.dz_dv, last, floor_m, h,
                                             slab_at);
    REQUIRE(end >= v);
    REQUIRE(end <= last);
    for (int r = v; r <= end; ++r) {
      INFO("row " << r << " run " << v << ".." << end);
      REQUIRE(reference_slab(line.z_at(r), floor_m, h) == slab);
    }
    if (previous >= 0 && slab != previous) ++*changes;
    previous = slab;
    v = end + 1;
  }
  return calls;
}

}  // namespace

TEST_CASE("column pass: runs of rows in one slab match the per-row slab, in few evaluations") {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    Line line;
    line.v_top = -50.0 + 600.0 * unit(rng);
    line.z_top = -1.0 + 5.0 * unit(rng);
    // Steep, shallow, flat and tiny slopes, both signs.
    const double slopes[] = {-0.05, -0.003, 0.0, 1e-300, 0.004, 0.05};
    line.dz_dv = slopes[trial % 6] * (0.5 + unit(rng));
    line.z_lo = trial % 3 == 0 ? line.z_top - 2.0 * unit(rng) : -1e9;
    line.z_hi = trial % 3 == 0 ? std::nextafter(line.z_top, -1e9) : 1e9;
    const double floor_m = -0.5 + unit(rng), h = 0.05 + 0.3 * unit(rng);
    const int first = static_cast<int>(100 * unit(rng)), last = first + 380;
    INFO("trial " << trial);
    int changes = 0;
    const int calls = walk(line, line.z_top - line.v_top * line.dz_dv, first, last, floor_m, h,
                           &changes);
    // About two evaluations a run and a few rows of margin at each boundary; where the clamp
    // holds the height the line is no guide: probes at doubling distances, log2(381) < 9 + 1.
    CHECK(calls <= 6 * (changes + 1) + (trial % 3 == 0 ? 10 : 0));
  }
}

TEST_CASE("column pass: a wrong line costs evaluations, never a wrong slab") {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    Line line{1.0 + unit(rng), 0.0, -0.01 * (0.5 + unit(rng)), -1e9, 1e9};
    int changes = 0;
    // The prediction several slabs off in either direction.
    const double offset = (trial % 2 == 0 ? 1.0 : -1.0) * (0.3 + unit(rng));
    walk(line, line.z_top + offset, 0, 479, 0.0, 0.2, &changes);
    CHECK(changes >= 1);
  }
}

TEST_CASE("column pass: the column's width is a template constant for 1, 2, 4 and 8 only") {
  for (int width = 1; width <= 9; ++width) {
    int seen = -1;
    map_detail::with_column_width(width, [&](auto w) { seen = decltype(w)::value; });
    const bool constant = width == 1 || width == 2 || width == 4 || width == 8;
    CHECK(seen == (constant ? width : 0));
  }
}

TEST_CASE("static map: slab boundaries are floor((z - slab_floor) / slab_height)'s") {
  StaticMapParams params;
  params.slab_floor_m = -0.3;
  params.slab_height_m = 0.2;
  const StaticMap map(params);
  REQUIRE(map.init_status() == Status::Ok);
  for (int k = -3; k <= kStaticMapSlabs + 2; ++k) {
    const double boundary = params.slab_floor_m + k * params.slab_height_m;
    for (double z : {std::nextafter(boundary, -1e9), boundary, std::nextafter(boundary, 1e9),
                     boundary + 0.5 * params.slab_height_m}) {
      INFO("z " << z);
      const int slab = reference_slab(z, params.slab_floor_m, params.slab_height_m);
      CHECK(map.slab_mask(z, z) == (1u << slab));
    }
  }
  CHECK(map.slab_mask(std::nan(""), std::nan("")) == 1u);
}
