#pragma once
// The renderer's view of a scenario world: the workspace's six faces as planes, the static
// boxes and cylinders, and one ellipsoid per walker, moved to its place at each frame time.
#include <vector>

#include "dodge/world/world.hpp"
#include "sim/scene.hpp"

namespace dodge::harness {

class SimScene {
 public:
  explicit SimScene(const world::World& world);
  // Moves the walkers to where they are at t_s (allocates nothing).
  void update(double t_s);
  const sim::Scene& scene() const { return scene_; }

 private:
  const world::World& world_;
  sim::Scene scene_;
  std::vector<world::ObstacleState> obstacles_;
  std::vector<int> primitive_of_obstacle_;  // scene id of each world obstacle
};

}  // namespace dodge::harness
