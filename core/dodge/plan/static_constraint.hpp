#pragma once
// Static obstacles (axis-aligned boxes in W, static_obstacle.hpp) as linear MPC rows: per stage k
// a small convex free region around the linearisation point p_bar_k, in the style of the safe
// flight corridors of Liu et al. 2017 ("Planning dynamically feasible trajectories for
// quadrotors using safe flight corridors", decomp_util), bounded by separating half-spaces.
//
// One face: the box B nearest to p_bar, q its closest point to p_bar and n the unit direction
// from p_bar toward B (q - p_bar normalised; p_bar inside or on B: minus the outward normal of
// B's nearest face). B is convex and q its closest point, so all of B lies in n^T x >= n^T q.
// Where p_bar keeps to it, q may instead be the closest point of B's footprint with n
// horizontal (box_side_point: B's prism over its footprint, and so B, lies beyond the plane)
// or of B's top or bottom with n vertical (box_level_point): faces along which the plan can
// slide past a wall or under a lintel; the nearest point's face is tilted toward the plan.
// The face keeps the MAV's ball of radius r (plus a margin) on the near side, with the MAV's
// Gaussian position uncertainty Sigma and the box's own (sigma_b, per axis: the pose's when the
// map saw it; StaticObstacleParams::box_uncertainty) handled as the moving obstacles' chance
// rows are (eq. 11 for a half-space):
//   n^T p <= n^T q - (r + margin) - c sqrt(2 (n^T Sigma n + sigma_b^2)),   c = erfinv(1 - 2 delta)
// (Sigma: StaticObstacleParams::position_uncertainty, the estimate's Sigma_0 by default)
// which for a half-space is exact: P(n^T p > n^T q - (r + margin)) <= delta, the two errors
// independent. p_bar itself
// satisfies it whenever B is farther than (r + margin) plus the chance term, so a clear plan is
// not cut. Every other box lying entirely in n^T x >= n^T q is separated by the same face and
// excluded; the next face comes from the nearest box left, up to faces_per_stage faces.
#include "dodge/plan/mpc_params.hpp"
#include "dodge/static_obstacle.hpp"
#include "dodge/types.hpp"

namespace dodge::plan {

struct BoxClosestPoint {
  Vec3 point_w = Vec3::Zero();           // q: the point of the box nearest to p
  // The box's outward unit normal at q toward p: (p - q)/|p - q| outside; inside or on the
  // surface the outward normal of the nearest face (ties: the first of -x, +x, -y, +y, -z, +z).
  Vec3 outward_normal_w = Vec3::UnitX();
  double distance_m = 0.0;               // |p - q| outside, minus the depth below q inside
};

// Closest point of box to p_w (its surface point when p_w is inside).
BoxClosestPoint box_closest_point(const StaticBox& box, const Vec3& p_w);

// The closest point of the box's footprint, for p_w beside it (false, out untouched, over or
// under the footprint): the normal horizontal, distance_m the horizontal distance. Its face is
// the vertical plane through that point: all of the box's prism over its footprint, so all of
// the box, lies beyond it.
bool box_side_point(const StaticBox& box, const Vec3& p_w, BoxClosestPoint* out);

// The closest point of the box's top (p_w above it) or bottom (p_w below it); false, out
// untouched, within the box's heights. The normal is vertical, distance_m the height
// difference. Its face is the horizontal plane of that top or bottom: all of the box lies
// beyond it.
bool box_level_point(const StaticBox& box, const Vec3& p_w, BoxClosestPoint* out);

// A half-space normal_w^T p <= offset_m.
struct StaticHalfSpace {
  Vec3 normal_w = Vec3::UnitX();
  double offset_m = 0.0;
  int box_index = -1;  // the box of the list the face was taken from
  int box_id = -1;     // its StaticBox::id (warm start matching, logs)
  bool unknown = false;  // its StaticBox::unknown: the FOV slack's, not the static slacks'
};

// The faces of one stage's free region, in the order they were found (nearest box first).
struct StaticFaces {
  int count = 0;
  StaticHalfSpace face[kMaxStaticFacesPerStage];
};

// offset_m - normal_w^T p: >= 0 on the free side.
inline double static_face_margin(const StaticHalfSpace& face, const Vec3& p_w) {
  return face.offset_m - face.normal_w.dot(p_w);
}

// Which of a stage's faces: all, the mapped boxes' (the static slacks') or the never-seen
// frontier's (`unknown`, the FOV slack's).
enum class FaceSet : unsigned char { All, Mapped, Unknown };

// min over the faces of the set of static_face_margin (+infinity without such faces).
double static_faces_margin(const StaticFaces& faces, const Vec3& p_w,
                           FaceSet which = FaceSet::All);

// True when every point of box lies in normal_w^T x >= threshold (up to 1e-9 m of round-off).
bool box_beyond_plane(const StaticBox& box, const Vec3& normal_w, double threshold);

// The face toward one box from the point closest was taken at (see the top of this file):
// n = -closest.outward_normal_w, clearance_m = r + margin,
// sigma_p_w the MAV's position covariance at the stage, box_variance_m2 the box's sigma_b^2,
// chance_c = erfinv(1 - 2 delta).
StaticHalfSpace static_half_space(const BoxClosestPoint& closest, const Mat3& sigma_p_w,
                                  double box_variance_m2, double chance_c, double clearance_m);

// Whether the segment from a_w to b_w meets the box (slab method; touching counts).
bool segment_crosses_box(const StaticBox& box, const Vec3& a_w, const Vec3& b_w);

// The free region around p_bar_w: up to max_faces faces, each from the nearest box (signed
// distance, ties: the lower index) not yet excluded and within search_radius_m. Of the box's
// vertical plane beside it (box_side_point) and its horizontal plane over or under it
// (box_level_point), the one p_bar keeps to by the larger margin is the face (ties: the
// vertical); when p_bar keeps to neither, the face at its closest point. A wall is a wall to
// fly beside rather than a top to climb over (a box a few slabs high would turn the plan up or
// down around it), a lintel a ceiling to pass under rather than a slope that stops the plan in
// front of a door, and a p_bar clear of every box by the clearance and the chance term is
// never cut off.
// box_uncertainty: each face adds its box's sigma_m^2 to the chance term.
StaticFaces static_free_region(const StaticBoxList& boxes, const Vec3& p_bar_w,
                               const Mat3& sigma_p_w, bool box_uncertainty, double chance_c,
                               double clearance_m, double search_radius_m, int max_faces);

}  // namespace dodge::plan
