#pragma once
// obstacles_truth.csv read back (as dodge-sim writes it): the true obstacles at each frame time.
#include <map>
#include <string>
#include <vector>

#include "dodge/world/world.hpp"

namespace dodge::harness {

class TruthTable {
 public:
  // Throws std::runtime_error "file:line: problem".
  static TruthTable read(const std::string& path);
  // The obstacles logged at t_s (within 1 us); false when that time was not logged.
  bool at(double t_s, std::vector<world::ObstacleState>& out) const;

 private:
  std::map<double, std::vector<world::ObstacleState>> by_time_;
};

}  // namespace dodge::harness
