#include "dodge/plan/static_constraint.hpp"

#include <cmath>
#include <utility>

namespace dodge::plan {

namespace {
// Boxes touching the separating plane within this (round-off of n^T x) count as beyond it.
constexpr double kPlaneTolerance_m = 1e-9;
}  // namespace

BoxClosestPoint box_closest_point(const StaticBox& box, const Vec3& p_w) {
  BoxClosestPoint out;
  const Vec3 q = p_w.cwiseMax(box.min_w).cwiseMin(box.max_w);
  const Vec3 d = p_w - q;
  const double distance = d.norm();
  if (distance > 0.0) {
    out.point_w = q;
    out.outward_normal_w = d / distance;
    out.distance_m = distance;
    return out;
  }
  // Inside or on the surface: the nearest face, by depth below it (faces -x, +x, -y, +y, -z, +z).
  int best_axis = 0;
  bool best_upper = false;
  double best_depth = INFINITY;
  for (int axis = 0; axis < 3; ++axis) {
    const double below_lower = p_w[axis] - box.min_w[axis];
    const double below_upper = box.max_w[axis] - p_w[axis];
    if (below_lower < best_depth) {
      best_depth = below_lower;
      best_axis = axis;
      best_upper = false;
    }
    if (below_upper < best_depth) {
      best_depth = below_upper;
      best_axis = axis;
      best_upper = true;
    }
  }
  out.point_w = p_w;
  out.point_w[best_axis] = best_upper ? box.max_w[best_axis] : box.min_w[best_axis];
  out.outward_normal_w = Vec3::Zero();
  out.outward_normal_w[best_axis] = best_upper ? 1.0 : -1.0;
  out.distance_m = -best_depth;
  return out;
}

bool box_side_point(const StaticBox& box, const Vec3& p_w, BoxClosestPoint* out) {
  const double dx = p_w.x() - std::fmin(std::fmax(p_w.x(), box.min_w.x()), box.max_w.x());
  const double dy = p_w.y() - std::fmin(std::fmax(p_w.y(), box.min_w.y()), box.max_w.y());
  const double horizontal = std::hypot(dx, dy);
  if (!(horizontal > 0.0)) return false;  // over or under the footprint
  out->point_w = Vec3(p_w.x() - dx, p_w.y() - dy,
                      std::fmin(std::fmax(p_w.z(), box.min_w.z()), box.max_w.z()));
  out->outward_normal_w = Vec3(dx / horizontal, dy / horizontal, 0.0);
  out->distance_m = horizontal;
  return true;
}

bool box_level_point(const StaticBox& box, const Vec3& p_w, BoxClosestPoint* out) {
  const bool over = p_w.z() > box.max_w.z();
  if (!over && !(p_w.z() < box.min_w.z())) return false;  // within the box's heights
  const Vec3 q = p_w.cwiseMax(box.min_w).cwiseMin(box.max_w);
  out->point_w = q;
  out->outward_normal_w = Vec3(0.0, 0.0, over ? 1.0 : -1.0);
  out->distance_m = std::fabs(p_w.z() - q.z());
  return true;
}

double static_faces_margin(const StaticFaces& faces, const Vec3& p_w, FaceSet which) {
  double margin = INFINITY;
  for (int j = 0; j < faces.count; ++j) {
    const bool unknown = faces.face[j].unknown;
    if (which == FaceSet::All || unknown == (which == FaceSet::Unknown))
      margin = std::fmin(margin, static_face_margin(faces.face[j], p_w));
  }
  return margin;
}

bool box_beyond_plane(const StaticBox& box, const Vec3& normal_w, double threshold) {
  // The box's lowest point along n is its corner with min where n > 0, max where n < 0.
  double lowest = 0.0;
  for (int i = 0; i < 3; ++i)
    lowest += normal_w[i] * (normal_w[i] >= 0.0 ? box.min_w[i] : box.max_w[i]);
  return lowest >= threshold - kPlaneTolerance_m;
}

StaticHalfSpace static_half_space(const BoxClosestPoint& closest, const Mat3& sigma_p_w,
                                  double box_variance_m2, double chance_c, double clearance_m) {
  StaticHalfSpace face;
  face.normal_w = -closest.outward_normal_w;
  const double variance = face.normal_w.dot(sigma_p_w * face.normal_w) + box_variance_m2;
  const double spread = std::sqrt(std::fmax(0.0, 2.0 * variance));
  face.offset_m = face.normal_w.dot(closest.point_w) - clearance_m - chance_c * spread;
  return face;
}

bool segment_crosses_box(const StaticBox& box, const Vec3& a_w, const Vec3& b_w) {
  double t_in = 0.0, t_out = 1.0;
  const Vec3 d = b_w - a_w;
  for (int i = 0; i < 3; ++i) {
    if (d[i] == 0.0) {
      if (a_w[i] < box.min_w[i] || a_w[i] > box.max_w[i]) return false;
      continue;
    }
    double t0 = (box.min_w[i] - a_w[i]) / d[i], t1 = (box.max_w[i] - a_w[i]) / d[i];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::fmax(t_in, t0);
    t_out = std::fmin(t_out, t1);
    if (t_in > t_out) return false;
  }
  return true;
}

StaticFaces static_free_region(const StaticBoxList& boxes, const Vec3& p_bar_w,
                               const Mat3& sigma_p_w, bool box_uncertainty, double chance_c,
                               double clearance_m, double search_radius_m, int max_faces) {
  StaticFaces out;
  const int n = boxes.size();
  bool excluded[kMaxStaticBoxes];
  double distance[kMaxStaticBoxes];
  for (int i = 0; i < n; ++i) {
    distance[i] = box_closest_point(boxes[i], p_bar_w).distance_m;
    excluded[i] = !(distance[i] <= search_radius_m);
  }
  const int faces = max_faces < kMaxStaticFacesPerStage ? max_faces : kMaxStaticFacesPerStage;
  while (out.count < faces) {
    int nearest = -1;
    for (int i = 0; i < n; ++i)
      if (!excluded[i] && (nearest < 0 || distance[i] < distance[nearest])) nearest = i;
    if (nearest < 0) break;
    BoxClosestPoint closest = box_closest_point(boxes[nearest], p_bar_w);
    const double box_sigma = box_uncertainty ? boxes[nearest].sigma_m : 0.0;
    const double box_var = box_sigma * box_sigma;
    StaticHalfSpace face = static_half_space(closest, sigma_p_w, box_var, chance_c, clearance_m);
    // The box's own vertical or horizontal plane instead, the one p_bar keeps to by more.
    double best_margin = -INFINITY;
    BoxClosestPoint axis_point;
    if (box_side_point(boxes[nearest], p_bar_w, &axis_point)) {
      const StaticHalfSpace wall = static_half_space(axis_point, sigma_p_w, box_var, chance_c, clearance_m);
      const double margin = static_face_margin(wall, p_bar_w);
      if (margin >= 0.0) {
        best_margin = margin;
        closest = axis_point;
        face = wall;
      }
    }
    if (box_level_point(boxes[nearest], p_bar_w, &axis_point)) {
      const StaticHalfSpace level = static_half_space(axis_point, sigma_p_w, box_var, chance_c, clearance_m);
      const double margin = static_face_margin(level, p_bar_w);
      if (margin >= 0.0 && margin > best_margin) {
        closest = axis_point;
        face = level;
      }
    }
    face.box_index = nearest;
    face.box_id = boxes[nearest].id;
    face.unknown = boxes[nearest].unknown;
    out.face[out.count++] = face;
    excluded[nearest] = true;
    const double threshold = face.normal_w.dot(closest.point_w);
    for (int i = 0; i < n; ++i)
      if (!excluded[i] && box_beyond_plane(boxes[i], face.normal_w, threshold)) excluded[i] = true;
  }
  return out;
}

}  // namespace dodge::plan
