#pragma once
// A scene for the synthetic depth renderer: planes (floor, walls, ceiling), yawed boxes, yawed
// ellipsoids and vertical cylinders, all in the world frame W of docs/design.md "Conventions" (x forward, y left,
// z up, metres). Each primitive gets an id (its index, in insertion order) that the renderer
// can write into a label image, so tests and the simulator know which object a pixel shows.
//
// The simulator moves objects by editing them in place (primitive(id)) or by clear() and
// re-adding them each frame: the storage is reused, so neither allocates once the scene has
// held as many primitives before.
#include <vector>

#include "dodge/types.hpp"

namespace dodge::sim {

enum class PrimitiveKind : unsigned char { Plane, Box, Ellipsoid, Cylinder };

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::Plane;
  // Plane: a point on it. Box, ellipsoid: the centre. Cylinder: the centre of its axis.
  Vec3 center = Vec3::Zero();
  // Plane: unused. Box: full edge lengths along its own x, y, z. Ellipsoid: semi-axes.
  // Cylinder: (radius, radius, full height).
  Vec3 extents = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // Plane only: unit normal (either side is visible)
  double yaw = 0.0;             // Box, ellipsoid: rotation about W's z axis, radians
};

class Scene {
 public:
  // Each add_* returns the new primitive's id. Non-finite or non-positive dimensions are a
  // programming error of the caller; they are clamped to a tiny positive size, not rejected.
  int add_plane(const Vec3& point, const Vec3& normal);
  int add_box(const Vec3& center, const Vec3& size, double yaw = 0.0);
  int add_ellipsoid(const Vec3& center, const Vec3& semi_axes, double yaw = 0.0);
  // A vertical cylinder standing on z = z_min, reaching z_min + height.
  int add_cylinder(double x, double y, double z_min, double radius, double height);

  // A standing person as the tests of issue 3 model one: an ellipsoid with semi-axes
  // (radius, radius, height / 2) whose lowest point is at (x, y, floor_z).
  int add_person(double x, double y, double radius = 0.4, double height = 1.8,
                 double floor_z = 0.0, double yaw = 0.0);
  // A rectangular room around the origin: floor at z = 0, a ceiling at `height` (when
  // height > 0) and four walls at x = x_min, x_max, y = y_min, y_max (infinite planes).
  void add_room(double x_min, double x_max, double y_min, double y_max, double height);

  int size() const { return static_cast<int>(primitives_.size()); }
  const Primitive& primitive(int id) const { return primitives_[static_cast<size_t>(id)]; }
  Primitive& primitive(int id) { return primitives_[static_cast<size_t>(id)]; }
  void clear() { primitives_.clear(); }
  void reserve(int n) { primitives_.reserve(static_cast<size_t>(n)); }

 private:
  int add(const Primitive& p);
  std::vector<Primitive> primitives_;
};

}  // namespace dodge::sim
