#include "dodge/harness/sim_scene.hpp"

namespace dodge::harness {

SimScene::SimScene(const world::World& world) : world_(world) {
  const world::Scenario& s = world.scenario();
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 n = Vec3::Unit(axis);
    scene_.add_plane(s.bounds_min, n);
    scene_.add_plane(s.bounds_max, n);
  }
  world_.obstacles_at(0.0, obstacles_);
  for (const world::ObstacleState& o : obstacles_) {
    switch (o.kind) {
      case world::ObstacleKind::Box:
        primitive_of_obstacle_.push_back(scene_.add_box(o.center, o.extent, o.yaw_rad));
        break;
      case world::ObstacleKind::Cylinder:
        primitive_of_obstacle_.push_back(scene_.add_cylinder(
            o.center.x(), o.center.y(), o.center.z() - 0.5 * o.extent.z(), o.extent.x(), o.extent.z()));
        break;
      case world::ObstacleKind::Walker:
        primitive_of_obstacle_.push_back(scene_.add_ellipsoid(o.center, o.extent, o.yaw_rad));
        break;
    }
  }
}

void SimScene::update(double t_s) {
  world_.obstacles_at(t_s, obstacles_);
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    if (obstacles_[i].kind != world::ObstacleKind::Walker) continue;
    sim::Primitive& p = scene_.primitive(primitive_of_obstacle_[i]);
    p.center = obstacles_[i].center;
    p.yaw = obstacles_[i].yaw_rad;
  }
}

}  // namespace dodge::harness
