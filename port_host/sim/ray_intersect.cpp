#include "sim/ray_intersect.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::sim {
namespace {

constexpr double kParallel = 1e-12;

Mat3 rz(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Mat3 r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

// Smaller root of a t^2 + b t + c = 0 above t_min, else the larger one above t_min.
double first_root_above(double a, double b, double c, double t_min) {
  if (a <= 0.0) return kNoHit;
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return kNoHit;
  const double sq = std::sqrt(disc);
  const double t0 = (-b - sq) / (2.0 * a);
  if (t0 > t_min) return t0;
  const double t1 = (-b + sq) / (2.0 * a);
  return t1 > t_min ? t1 : kNoHit;
}

double intersect_plane(const PreparedPrimitive& p, const Vec3& d, double t_min) {
  const double denom = p.normal.dot(d);
  if (std::abs(denom) < kParallel) return kNoHit;
  const double t = p.plane_offset / denom;
  return t > t_min ? t : kNoHit;
}

// Slab test in the box frame.
double intersect_box(const PreparedPrimitive& p, const Vec3& d, double t_min) {
  double t_near = -kNoHit, t_far = kNoHit;
  for (int i = 0; i < 3; ++i) {
    const double half = 0.5 * p.extents[i];
    const double o = p.origin_local[i];
    if (std::abs(d[i]) < kParallel) {
      if (o < -half || o > half) return kNoHit;
      continue;
    }
    double t1 = (-half - o) / d[i], t2 = (half - o) / d[i];
    if (t1 > t2) std::swap(t1, t2);
    t_near = std::max(t_near, t1);
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return kNoHit;
  }
  if (t_near > t_min) return t_near;
  return t_far > t_min ? t_far : kNoHit;  // the camera is inside the box
}

// In the frame where the ellipsoid is the unit sphere.
double intersect_ellipsoid(const PreparedPrimitive& p, const Vec3& d, double t_min) {
  const Vec3 o = p.origin_local.cwiseProduct(p.inv_extents);
  const Vec3 ds = d.cwiseProduct(p.inv_extents);
  return first_root_above(ds.squaredNorm(), 2.0 * o.dot(ds), o.squaredNorm() - 1.0, t_min);
}

// Side surface (a circle in x-y, clipped to the height) and the two caps.
double intersect_cylinder(const PreparedPrimitive& p, const Vec3& d, double t_min) {
  const Vec3& o = p.origin_local;
  const double r = p.extents.x(), half_h = 0.5 * p.extents.z();
  double best = kNoHit;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > kParallel) {
    const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - 4.0 * a * c;
    if (disc >= 0.0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a)}) {
        if (t > t_min && t < best && std::abs(o.z() + t * d.z()) <= half_h) best = t;
      }
    }
  }
  if (std::abs(d.z()) > kParallel) {
    for (double z : {-half_h, half_h}) {
      const double t = (z - o.z()) / d.z();
      if (t <= t_min || t >= best) continue;
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (x * x + y * y <= r * r) best = t;
    }
  }
  return best;
}

}  // namespace

PreparedPrimitive prepare(const Primitive& primitive, const Vec3& ray_origin_w) {
  PreparedPrimitive p;
  p.kind = primitive.kind;
  p.extents = primitive.extents;
  switch (primitive.kind) {
    case PrimitiveKind::Plane:
      p.normal = primitive.normal;
      p.plane_offset = primitive.normal.dot(primitive.center - ray_origin_w);
      break;
    case PrimitiveKind::Box:
      p.to_local = rz(-primitive.yaw);
      p.bounding_radius = 0.5 * primitive.extents.norm();
      break;
    case PrimitiveKind::Ellipsoid:
      p.to_local = rz(-primitive.yaw);
      p.inv_extents = primitive.extents.cwiseInverse();
      p.bounding_radius = primitive.extents.maxCoeff();
      break;
    case PrimitiveKind::Cylinder:
      p.bounding_radius = std::hypot(primitive.extents.x(), 0.5 * primitive.extents.z());
      break;
  }
  p.origin_local = p.to_local * (ray_origin_w - primitive.center);
  return p;
}

double intersect(const PreparedPrimitive& p, const Vec3& dir_w, double t_min) {
  if (p.kind == PrimitiveKind::Plane) return intersect_plane(p, dir_w, t_min);
  return intersect_in_object_frame(p, p.to_local * dir_w, t_min);
}

double intersect_in_object_frame(const PreparedPrimitive& p, const Vec3& d, double t_min) {
  switch (p.kind) {
    case PrimitiveKind::Plane:
      return kNoHit;
    case PrimitiveKind::Box:
      return intersect_box(p, d, t_min);
    case PrimitiveKind::Ellipsoid:
      return intersect_ellipsoid(p, d, t_min);
    case PrimitiveKind::Cylinder:
      return intersect_cylinder(p, d, t_min);  // to_local is the identity
  }
  return kNoHit;
}

}  // namespace dodge::sim
