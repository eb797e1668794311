// Static obstacles as MPC faces (static_constraint.hpp): the closest point of a box, the
// half-space toward it with the chance term, and the free region of several boxes.
#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dodge/math/erfinv.hpp"
#include "dodge/plan/static_constraint.hpp"
#include "plan_test_support.hpp"

using namespace dodge;
using namespace dodge::plan;

namespace {
StaticBox make_box(const Vec3& min_w, const Vec3& max_w, int id = 0) {
  StaticBox b;
  b.min_w = min_w;
  b.max_w = max_w;
  b.id = id;
  return b;
}
// The box of the analytic cases: [0, 1] x [0, 2] x [0, 3].
const StaticBox kBox = make_box(Vec3(0, 0, 0), Vec3(1, 2, 3));

void check_closest(const Vec3& p, const Vec3& q, const Vec3& outward, double distance) {
  const BoxClosestPoint c = box_closest_point(kBox, p);
  CHECK(c.point_w.isApprox(q, 1e-15));
  CHECK(c.outward_normal_w.isApprox(outward, 1e-15));
  CHECK(c.distance_m == Approx(distance).margin(1e-15));
}

double chance_spread(const Vec3& n, const Mat3& sigma) { return std::sqrt(2.0 * n.dot(sigma * n)); }
}  // namespace

TEST_CASE("the closest point of a box, its outward normal and the signed distance", "[unit]") {
  SECTION("beside each of the six faces") {
    check_closest(Vec3(-0.5, 1.0, 1.5), Vec3(0.0, 1.0, 1.5), Vec3(-1, 0, 0), 0.5);
    check_closest(Vec3(1.7, 1.0, 1.5), Vec3(1.0, 1.0, 1.5), Vec3(1, 0, 0), 0.7);
    check_closest(Vec3(0.5, -0.25, 1.5), Vec3(0.5, 0.0, 1.5), Vec3(0, -1, 0), 0.25);
    check_closest(Vec3(0.5, 3.0, 1.5), Vec3(0.5, 2.0, 1.5), Vec3(0, 1, 0), 1.0);
    check_closest(Vec3(0.5, 1.0, -2.0), Vec3(0.5, 1.0, 0.0), Vec3(0, 0, -1), 2.0);
    check_closest(Vec3(0.5, 1.0, 3.125), Vec3(0.5, 1.0, 3.0), Vec3(0, 0, 1), 0.125);
  }
  SECTION("at an edge: the direction from the edge") {
    check_closest(Vec3(-0.3, -0.4, 1.5), Vec3(0.0, 0.0, 1.5), Vec3(-0.6, -0.8, 0.0), 0.5);
  }
  SECTION("at a corner: the direction from the corner") {
    check_closest(Vec3(2.0, 4.0, 5.0), Vec3(1.0, 2.0, 3.0), Vec3(1.0, 2.0, 2.0) / 3.0, 3.0);
  }
  SECTION("inside: the nearest face, distance minus the depth") {
    check_closest(Vec3(0.2, 1.0, 1.5), Vec3(0.0, 1.0, 1.5), Vec3(-1, 0, 0), -0.2);
    check_closest(Vec3(0.5, 1.9, 1.5), Vec3(0.5, 2.0, 1.5), Vec3(0, 1, 0), -0.1);
    check_closest(Vec3(0.5, 1.0, 2.75), Vec3(0.5, 1.0, 3.0), Vec3(0, 0, 1), -0.25);
    // The centre of a cube face-ties: the first of -x, +x, -y, +y, -z, +z.
    const StaticBox cube = make_box(Vec3(0, 0, 0), Vec3(2, 2, 2));
    const BoxClosestPoint c = box_closest_point(cube, Vec3(1, 1, 1));
    CHECK(c.outward_normal_w == Vec3(-1, 0, 0));
    CHECK(c.point_w == Vec3(0, 1, 1));
    CHECK(c.distance_m == -1.0);
  }
  SECTION("on the surface: distance 0 and the face's normal") {
    check_closest(Vec3(1.0, 1.0, 1.5), Vec3(1.0, 1.0, 1.5), Vec3(1, 0, 0), 0.0);
    check_closest(Vec3(0.5, 1.0, 0.0), Vec3(0.5, 1.0, 0.0), Vec3(0, 0, -1), 0.0);
  }
}

TEST_CASE("the half-space toward one box: analytic values", "[unit]") {
  // A wall 2 m ahead of p_bar, the MAV's position standard deviation 0.1 m in every axis.
  const StaticBox wall = make_box(Vec3(2.0, -5.0, 0.0), Vec3(2.2, 5.0, 3.0), 7);
  const Vec3 p_bar(0.0, 0.0, 1.5);
  const Mat3 sigma = Mat3::Identity() * 0.01;
  const double c = erfinv(1.0 - 2.0 * 0.03);
  const double clearance = 0.4 + 0.1;
  const StaticHalfSpace face =
      static_half_space(box_closest_point(wall, p_bar), sigma, 0.0, c, clearance);
  const double offset = 2.0 - clearance - c * std::sqrt(2.0 * 0.01);
  CHECK(face.normal_w == Vec3(1, 0, 0));
  CHECK(face.offset_m == Approx(offset).epsilon(1e-15));
  CHECK(static_face_margin(face, p_bar) == Approx(offset).epsilon(1e-15));
  CHECK(static_face_margin(face, Vec3(1.4, 3.0, 0.2)) == Approx(offset - 1.4).epsilon(1e-14));

  SECTION("the box's own sigma adds to the MAV's variance along the normal") {
    // Mapped with a pose sigma of 0.05 m: n^T Sigma n + sigma_b^2 = 0.01 + 0.0025.
    StaticBox mapped = wall;
    mapped.sigma_m = 0.05;
    const double wider = 2.0 - clearance - c * std::sqrt(2.0 * (0.01 + 0.0025));
    CHECK(static_half_space(box_closest_point(mapped, p_bar), sigma, 0.0025, c, clearance)
              .offset_m == Approx(wider).epsilon(1e-15));
    StaticBoxList one;
    one.push_back(mapped);
    const StaticFaces with = static_free_region(one, p_bar, sigma, true, c, clearance, 3.0, 4);
    const StaticFaces without = static_free_region(one, p_bar, sigma, false, c, clearance, 3.0, 4);
    REQUIRE(with.count == 1);
    REQUIRE(without.count == 1);
    CHECK(with.face[0].offset_m == Approx(wider).epsilon(1e-15));
    CHECK(without.face[0].offset_m == Approx(offset).epsilon(1e-15));
    // No chance term (c = 0): neither uncertainty moves the face.
    CHECK(static_free_region(one, p_bar, sigma, true, 0.0, clearance, 3.0, 4).face[0].offset_m ==
          Approx(2.0 - clearance).epsilon(1e-15));
  }

  SECTION("the free region of a plan's stage: one face per separating plane") {
    // A second wall segment behind the first (separated by its plane) and a pillar to the left.
    StaticBoxList boxes;
    boxes.push_back(wall);
    boxes.push_back(make_box(Vec3(2.5, -1.0, 0.0), Vec3(3.0, 1.0, 3.0), 8));
    boxes.push_back(make_box(Vec3(0.5, 1.0, 0.0), Vec3(1.0, 1.5, 3.0), 9));
    boxes.push_back(make_box(Vec3(-9.0, 0.0, 0.0), Vec3(-8.0, 1.0, 3.0), 10));  // beyond 3 m
    const StaticFaces region = static_free_region(boxes, p_bar, sigma, true, c, clearance, 3.0, 4);
    REQUIRE(region.count == 2);
    // Nearest first: the pillar (1.0 m to the left, its corner at (0.5, 1)), then the wall.
    CHECK(region.face[0].box_id == 9);
    CHECK(region.face[0].box_index == 2);
    CHECK(region.face[0].normal_w.isApprox(Vec3(0.5, 1.0, 0.0).normalized(), 1e-15));
    CHECK(region.face[1].box_id == 7);
    CHECK(region.face[1].offset_m == Approx(offset).epsilon(1e-15));
    CHECK(static_faces_margin(region, p_bar) ==
          Approx(std::sqrt(1.25) - clearance - c * std::sqrt(0.02)).epsilon(1e-14));
    SECTION("one face at most") {
      const StaticFaces one = static_free_region(boxes, p_bar, sigma, true, c, clearance, 3.0, 1);
      REQUIRE(one.count == 1);
      CHECK(one.face[0].box_id == 9);
    }
    SECTION("no box within the search radius") {
      CHECK(static_free_region(boxes, Vec3(0.0, 20.0, 1.5), sigma, true, c, clearance, 3.0, 4).count ==
            0);
    }
  }
}

TEST_CASE("beside a box the face is its vertical plane, over or under it its horizontal one", "[unit]") {
  // A box 0.4 m high (a cell's few slabs) with p_bar 0.6 m beside it and 0.2 m above its top.
  const StaticBox low = make_box(Vec3(1.0, -1.0, 0.8), Vec3(1.2, 1.0, 1.2), 3);
  const Mat3 sigma = Mat3::Identity() * 1e-4;
  const double c = erfinv(1.0 - 2.0 * 0.03);
  const double clearance = 0.4;
  const Vec3 p_bar(0.4, 0.0, 1.4);
  BoxClosestPoint side;
  REQUIRE(box_side_point(low, p_bar, &side));
  CHECK(side.point_w.isApprox(Vec3(1.0, 0.0, 1.2), 1e-15));
  CHECK(side.outward_normal_w == Vec3(-1, 0, 0));
  CHECK(side.distance_m == Approx(0.6).epsilon(1e-15));
  StaticBoxList boxes;
  boxes.push_back(low);
  const StaticFaces region = static_free_region(boxes, p_bar, sigma, true, c, clearance, 3.0, 4);
  REQUIRE(region.count == 1);
  // The face toward its closest point (the top edge) would tilt up by 18 degrees and push the
  // plan over the box; the vertical plane keeps it beside.
  CHECK(region.face[0].normal_w == Vec3(1, 0, 0));
  CHECK(static_face_margin(region.face[0], p_bar) ==
        Approx(0.6 - clearance - c * std::sqrt(2e-4)).epsilon(1e-14));

  // Its top is 0.2 m below p_bar, nearer than the clearance: the vertical plane wins.
  BoxClosestPoint level;
  REQUIRE(box_level_point(low, p_bar, &level));
  CHECK(level.distance_m == Approx(0.2).epsilon(1e-12));
  CHECK_FALSE(box_level_point(low, Vec3(0.4, 0.0, 1.0), &level));  // within its heights

  // p: where the plan is; beside: what box_side_point says; normal: the one face's expected normal.
  auto one_face = [&](const Vec3& p, bool beside, const Vec3& normal) {
    CHECK(box_side_point(low, p, &side) == beside);
    const StaticFaces r = static_free_region(boxes, p, sigma, true, c, clearance, 3.0, 4);
    REQUIRE(r.count == 1);
    CHECK(r.face[0].normal_w.isApprox(normal, 1e-15));
    CHECK(static_face_margin(r.face[0], p) > 0.0);
  };
  SECTION("above the heights grown by the clearance: of side and top, the side's larger margin") {
    // Side: 0.6 - 0.4 - 0.027 = 0.17 m; top: 0.5 - 0.4 - 0.027 = 0.07 m.
    one_face(Vec3(0.4, 0.0, 1.7), true, Vec3(1, 0, 0));
  }
  SECTION("far above it: the top's larger margin") {
    // Side: 1.0 - 0.43 = 0.57 m; top: 1.3 - 0.43 = 0.87 m.
    one_face(Vec3(0.0, 0.0, 2.5), true, Vec3(0, 0, -1));
  }
  SECTION("under its edge, nearer than the clearance beside it: the bottom's plane") {
    // A lintel ahead of a plan that passes under it: the closest point's face would tilt by
    // 63 degrees toward the plan and stop it in front of the door.
    REQUIRE(box_level_point(low, Vec3(0.7, 0.0, 0.2), &level));
    CHECK(level.point_w.isApprox(Vec3(1.0, 0.0, 0.8), 1e-15));
    CHECK(level.outward_normal_w == Vec3(0, 0, -1));
    CHECK(level.distance_m == Approx(0.6).epsilon(1e-15));
    one_face(Vec3(0.7, 0.0, 0.2), true, Vec3(0, 0, 1));
  }
  SECTION("over the footprint: the top's face") {
    one_face(Vec3(1.1, 0.0, 1.7), false, Vec3(0, 0, -1));
  }
  SECTION("nearer than the clearance beside it, above its top: the closest point's face") {
    // The vertical plane would cut p_bar off (0.3 m < 0.4 m) where the box is 0.5 m away.
    one_face(Vec3(0.7, 0.0, 1.6), true, Vec3(0.3, 0.0, -0.4).normalized());
  }
}

TEST_CASE("static faces keep the inflated boxes out and a clear p_bar in", "[property]") {
  const int seed = GENERATE(range(1, 41));
  std::mt19937_64 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> centre(-3.0, 3.0), size(0.05, 1.5), unit(0.0, 1.0);
  std::uniform_int_distribution<int> box_count(1, 10), face_count(1, kMaxStaticFacesPerStage);
  StaticBoxList boxes;
  const int nb = box_count(rng);
  for (int i = 0; i < nb; ++i) {
    const Vec3 c(centre(rng), centre(rng), centre(rng));
    const Vec3 h(size(rng), size(rng), size(rng));
    boxes.push_back(make_box(c - h, c + h, 100 + i));
  }
  const Vec3 p_bar(centre(rng), centre(rng), centre(rng));
  const Mat3 sigma = test::random_covariance(rng, 0.0, 0.2);
  const double c = erfinv(1.0 - 2.0 * 0.03);
  const double clearance = 0.5;
  const double search = 3.0;
  const int max_faces = face_count(rng);
  const StaticFaces region = static_free_region(boxes, p_bar, sigma, true, c, clearance, search, max_faces);
  REQUIRE(region.count <= max_faces);

  // The separating plane of a face: n^T x = offset + clearance + c sqrt(2 n^T Sigma n).
  auto plane = [&](const StaticHalfSpace& f) {
    return f.offset_m + clearance + c * chance_spread(f.normal_w, sigma);
  };
  for (int j = 0; j < region.count; ++j) {
    const StaticHalfSpace& f = region.face[j];
    const StaticBox& b = boxes[f.box_index];
    REQUIRE(f.normal_w.norm() == Approx(1.0).epsilon(1e-12));
    // p_bar's margin is a distance less the clearance and the chance term: to the box, or, for
    // the box's vertical (horizontal) plane that keeps p_bar, the horizontal (vertical) one.
    const double d = box_closest_point(b, p_bar).distance_m;
    BoxClosestPoint side, level;
    const bool beside = box_side_point(b, p_bar, &side);
    const bool over_or_under = box_level_point(b, p_bar, &level);
    const Vec3 normal_3d = -box_closest_point(b, p_bar).outward_normal_w;
    auto margin_of = [&](bool exists, const BoxClosestPoint& at) {
      return exists ? at.distance_m - clearance - c * chance_spread(at.outward_normal_w, sigma)
                    : -INFINITY;
    };
    const double side_margin = margin_of(beside, side);
    const double level_margin = margin_of(over_or_under, level);
    if (side_margin >= 0.0 || level_margin >= 0.0) {
      // The vertical plane beside the box or the horizontal one over or under it, whichever
      // p_bar keeps to by more.
      const BoxClosestPoint& axis = side_margin >= level_margin ? side : level;
      REQUIRE(f.normal_w.isApprox(-axis.outward_normal_w, 1e-12));
      REQUIRE(static_face_margin(f, p_bar) ==
              Approx(std::fmax(side_margin, level_margin)).margin(1e-12));
    } else {
      // Neither: the closest point's face.
      REQUIRE(f.normal_w.isApprox(normal_3d, 1e-12));
      REQUIRE(static_face_margin(f, p_bar) ==
              Approx(d - clearance - c * chance_spread(f.normal_w, sigma)).margin(1e-12));
    }
    // Every point of the box inflated by the clearance is infeasible: sampled box points moved
    // by anything shorter than the clearance, and the box's lowest corner along n moved by
    // the clearance toward p_bar.
    for (int t = 0; t < 200; ++t) {
      const Vec3 x = b.min_w + (b.max_w - b.min_w).cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
      Vec3 v(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
      v *= 0.999999 * clearance * unit(rng) / v.norm();
      REQUIRE(static_face_margin(f, x + v) < 0.0);
    }
    Vec3 corner;
    for (int i = 0; i < 3; ++i) corner[i] = f.normal_w[i] >= 0.0 ? b.min_w[i] : b.max_w[i];
    const Vec3 lowest = corner - 0.999999 * clearance * f.normal_w;
    REQUIRE(static_face_margin(f, lowest) < 0.0);
  }
  // A box that gave no face was excluded by one: it lies beyond that face's plane. With fewer
  // faces than allowed, every box within the search radius was either a face's or excluded.
  if (region.count < max_faces)
    for (int i = 0; i < boxes.size(); ++i) {
      if (!(box_closest_point(boxes[i], p_bar).distance_m <= search)) continue;
      bool separated = false;
      for (int j = 0; j < region.count; ++j)
        separated = separated || box_beyond_plane(boxes[i], region.face[j].normal_w, plane(region.face[j]));
      REQUIRE(separated);
    }
  // A p_bar clear of every box by more than the clearance and the largest chance term is
  // feasible for every face (no needless cut).
  const double worst_spread = std::sqrt(2.0 * Eigen::SelfAdjointEigenSolver<Mat3>(sigma).eigenvalues().maxCoeff());
  double nearest = INFINITY;
  for (const StaticBox& b : boxes) nearest = std::fmin(nearest, box_closest_point(b, p_bar).distance_m);
  if (nearest > clearance + c * worst_spread) REQUIRE(static_faces_margin(region, p_bar) > 0.0);
}

TEST_CASE("a clear p_bar is never cut: placed outside every inflated box", "[property]") {
  const int seed = GENERATE(range(1, 21));
  std::mt19937_64 rng(static_cast<unsigned>(1000 + seed));
  std::uniform_real_distribution<double> centre(-4.0, 4.0), size(0.05, 1.0);
  StaticBoxList boxes;
  for (int i = 0; i < 12; ++i) {
    const Vec3 c(centre(rng), centre(rng), 0.0);
    const Vec3 h(size(rng), size(rng), 2.0);
    boxes.push_back(make_box(c - h, c + h, i));
  }
  const Mat3 sigma = test::random_covariance(rng, 0.01, 0.1);
  const double c = erfinv(1.0 - 2.0 * 0.03);
  const double needed = 0.5 + c * std::sqrt(2.0 * Eigen::SelfAdjointEigenSolver<Mat3>(sigma).eigenvalues().maxCoeff());
  // The first sampled point that is clear by more than needed (there is room at |x| <= 6).
  std::uniform_real_distribution<double> where(-6.0, 6.0);
  Vec3 p_bar = Vec3::Zero();
  bool found = false;
  for (int t = 0; t < 10000 && !found; ++t) {
    p_bar = Vec3(where(rng), where(rng), 0.0);
    double nearest = INFINITY;
    for (const StaticBox& b : boxes) nearest = std::fmin(nearest, box_closest_point(b, p_bar).distance_m);
    found = nearest > needed;
  }
  REQUIRE(found);
  const StaticFaces region = static_free_region(boxes, p_bar, sigma, true, c, 0.5, 3.0, kMaxStaticFacesPerStage);
  REQUIRE(static_faces_margin(region, p_bar) > 0.0);
}

TEST_CASE("static_faces_margin over all faces, the mapped ones or the unknown ones", "[unit]") {
  StaticFaces faces;
  faces.count = 2;
  faces.face[0].normal_w = Vec3::UnitX();  // x <= 2: margin 2 - x
  faces.face[0].offset_m = 2.0;
  faces.face[1].normal_w = Vec3::UnitY();  // y <= 1, the frontier's: margin 1 - y
  faces.face[1].offset_m = 1.0;
  faces.face[1].unknown = true;
  const Vec3 p(0.5, 0.25, 1.0);
  CHECK(static_faces_margin(faces, p) == 0.75);
  CHECK(static_faces_margin(faces, p, FaceSet::All) == 0.75);
  CHECK(static_faces_margin(faces, p, FaceSet::Mapped) == 1.5);
  CHECK(static_faces_margin(faces, p, FaceSet::Unknown) == 0.75);
  faces.count = 1;
  CHECK(static_faces_margin(faces, p, FaceSet::Unknown) == INFINITY);
  CHECK(static_faces_margin(StaticFaces{}, p) == INFINITY);
}
