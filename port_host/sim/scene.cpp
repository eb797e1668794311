#include "sim/scene.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::sim {
namespace {

constexpr double kMinExtent = 1e-6;

double positive(double v) { return std::isfinite(v) ? std::max(v, kMinExtent) : kMinExtent; }
Vec3 positive(const Vec3& v) { return Vec3(positive(v.x()), positive(v.y()), positive(v.z())); }

}  // namespace

int Scene::add(const Primitive& p) {
  primitives_.push_back(p);
  return static_cast<int>(primitives_.size()) - 1;
}

int Scene::add_plane(const Vec3& point, const Vec3& normal) {
  Primitive p;
  p.kind = PrimitiveKind::Plane;
  p.center = point;
  const double n = normal.norm();
  p.normal = (n > 0.0 && std::isfinite(n)) ? Vec3(normal / n) : Vec3(Vec3::UnitZ());
  return add(p);
}

int Scene::add_box(const Vec3& center, const Vec3& size, double yaw) {
  Primitive p;
  p.kind = PrimitiveKind::Box;
  p.center = center;
  p.extents = positive(size);
  p.yaw = yaw;
  return add(p);
}

int Scene::add_ellipsoid(const Vec3& center, const Vec3& semi_axes, double yaw) {
  Primitive p;
  p.kind = PrimitiveKind::Ellipsoid;
  p.center = center;
  p.extents = positive(semi_axes);
  p.yaw = yaw;
  return add(p);
}

int Scene::add_cylinder(double x, double y, double z_min, double radius, double height) {
  Primitive p;
  p.kind = PrimitiveKind::Cylinder;
  const double h = positive(height);
  p.center = Vec3(x, y, z_min + 0.5 * h);
  p.extents = Vec3(positive(radius), positive(radius), h);
  return add(p);
}

int Scene::add_person(double x, double y, double radius, double height, double floor_z,
                      double yaw) {
  const double c = 0.5 * positive(height);
  return add_ellipsoid(Vec3(x, y, floor_z + c), Vec3(radius, radius, c), yaw);
}

void Scene::add_room(double x_min, double x_max, double y_min, double y_max, double height) {
  add_plane(Vec3::Zero(), Vec3::UnitZ());
  if (height > 0.0) add_plane(Vec3(0.0, 0.0, height), Vec3::UnitZ());
  add_plane(Vec3(x_min, 0.0, 0.0), Vec3::UnitX());
  add_plane(Vec3(x_max, 0.0, 0.0), Vec3::UnitX());
  add_plane(Vec3(0.0, y_min, 0.0), Vec3::UnitY());
  add_plane(Vec3(0.0, y_max, 0.0), Vec3::UnitY());
}

}  // namespace dodge::sim
