#pragma once
// The scenario's moving world at any time: where every obstacle is, how fast it moves, and the
// paper's separation between the MAV and each obstacle. Obstacle ids are stable: static
// obstacles first (in scenario order), then walkers.
#include <string>
#include <vector>

#include "dodge/types.hpp"
#include "dodge/world/scenario.hpp"
#include "dodge/world/walker.hpp"

namespace dodge::world {

// The numeric values are the `kind` column of obstacles_truth.csv.
enum class ObstacleKind : unsigned char { Box = 0, Cylinder = 1, Walker = 2 };
const char* to_string(ObstacleKind kind);

struct ObstacleState {
  int id = 0;
  ObstacleKind kind = ObstacleKind::Box;
  Vec3 center = Vec3::Zero();
  Vec3 velocity = Vec3::Zero();
  Vec3 extent = Vec3::Zero();  // walker: semi-axes; box: full size; cylinder: (r, r, height)
  double yaw_rad = 0.0;
};

class World {
 public:
  explicit World(const Scenario& scenario);

  const Scenario& scenario() const { return scenario_; }
  int obstacle_count() const { return static_cast<int>(statics_.size() + walkers_.size()); }

  // All obstacles at t_s, in id order.
  std::vector<ObstacleState> obstacles_at(double t_s) const;
  void obstacles_at(double t_s, std::vector<ObstacleState>& out) const;

  // Signed distance from p_w to the surface of one obstacle (negative inside).
  static double separation(const ObstacleState& obstacle, const Vec3& p_w);
  // Distance from p_w to the nearest face of the workspace box (negative outside it).
  double wall_clearance(const Vec3& p_w) const;
  // Horizontal distance from p_w to the nearest of the four side walls (negative outside).
  double side_wall_clearance(const Vec3& p_w) const;

 private:
  Scenario scenario_;
  std::vector<StaticObstacleSpec> statics_;
  std::vector<Walker> walkers_;
};

}  // namespace dodge::world
