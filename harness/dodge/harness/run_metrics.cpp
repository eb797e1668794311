#include "dodge/harness/run_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::harness {

void StaticUsage::add(const plan::MpcInfo& info) {
  ++steps;
  if (info.static_slack > kSlackUsedM) ++slack_steps;
  max_slack_m = std::max(max_slack_m, info.static_slack);
  boxes_sum += info.num_static_boxes;
  faces_sum += info.num_static_faces;
  if (info.num_static_faces > 0) {
    min_margin_m = steps_with_faces == 0 ? info.min_static_margin
                                         : std::min(min_margin_m, info.min_static_margin);
    ++steps_with_faces;
  }
}

void StaticUsage::merge(const StaticUsage& other) {
  if (other.steps_with_faces > 0)
    min_margin_m = steps_with_faces == 0 ? other.min_margin_m : std::min(min_margin_m, other.min_margin_m);
  steps += other.steps;
  slack_steps += other.slack_steps;
  max_slack_m = std::max(max_slack_m, other.max_slack_m);
  boxes_sum += other.boxes_sum;
  faces_sum += other.faces_sum;
  steps_with_faces += other.steps_with_faces;
}

double StaticUsage::mean_boxes() const {
  return steps ? static_cast<double>(boxes_sum) / static_cast<double>(steps) : 0.0;
}

double StaticUsage::mean_faces() const {
  return steps ? static_cast<double>(faces_sum) / static_cast<double>(steps) : 0.0;
}

RunMonitor::RunMonitor(const world::World& world, RunResult& result, double sample_period_s)
    : world_(world), result_(result), sample_period_s_(sample_period_s) {}

std::string separation_target_name(const world::ObstacleState* obstacle) {
  if (obstacle == nullptr) return "wall";
  return std::string(obstacle->kind == world::ObstacleKind::Walker ? "walker " : "static ") +
         std::to_string(obstacle->id);
}

double RunMonitor::on_plant_step(double t_s, const Vec3& p_w, const Vec3& v_w) {
  world_.obstacles_at(t_s, obstacles_);
  double nearest_obstacle = 1e9;
  const world::ObstacleState* nearest_target = nullptr;
  for (const world::ObstacleState& o : obstacles_) {
    const double d = world::World::separation(o, p_w);
    if (d < nearest_obstacle) nearest_obstacle = d, nearest_target = &o;
  }
  const double wall = world_.side_wall_clearance(p_w);
  // Ties go to the obstacle: a person against a wall is what the MAV came close to.
  const double nearest = std::min(nearest_obstacle, wall);
  if (wall < nearest_obstacle) nearest_target = nullptr;
  result_.min_obstacle_separation_m = std::min(result_.min_obstacle_separation_m, nearest_obstacle);
  if (nearest < result_.min_separation_m) {
    result_.min_separation_m = nearest;
    result_.min_separation_time_s = t_s;
    result_.min_separation_to = separation_target_name(nearest_target);
  }
  const double radius = world_.scenario().mav.radius_m;
  if (nearest < radius) {
    result_.collision = true;
    auto touched = [&](const std::string& name) {
      if (std::find(result_.collided_with.begin(), result_.collided_with.end(), name) ==
          result_.collided_with.end())
        result_.collided_with.push_back(name);
    };
    // Every surface within the radius, not only the nearest: a MAV between a wall and a person
    // can touch both.
    for (const world::ObstacleState& o : obstacles_)
      if (world::World::separation(o, p_w) < radius) touched(separation_target_name(&o));
    if (wall < radius) touched(separation_target_name(nullptr));
  }
  result_.min_wall_clearance_m = std::min(result_.min_wall_clearance_m, world_.wall_clearance(p_w));
  result_.max_speed_mps = std::max(result_.max_speed_mps, v_w.norm());
  ++result_.plant_steps;
  if (v_w.head<2>().norm() > kOverSpeedLimitRatio * world_.scenario().mav.max_speed_mps)
    ++result_.over_speed_limit_steps;
  if (t_s + 1e-9 >= next_sample_t_s_) {
    result_.separation_samples_m.push_back(nearest);
    next_sample_t_s_ += sample_period_s_;
  }
  return nearest_obstacle;
}

void score_tracks(const std::vector<world::ObstacleState>& obstacles,
                  const std::vector<TrackSample>& tracks, double match_gate_m,
                  const WorkspaceBounds* workspace, RunResult& result,
                  std::vector<TrackError>* frame_errors) {
  if (frame_errors) frame_errors->clear();
  for (const TrackSample& tr : tracks) {
    if (!tr.confirmed) continue;
    double nearest_surface = 1e9;
    const world::ObstacleState* walker = nullptr;
    double walker_dist = 1e9;
    for (const world::ObstacleState& o : obstacles) {
      nearest_surface = std::min(nearest_surface, world::World::separation(o, tr.p_w));
      if (o.kind == world::ObstacleKind::Walker) {
        const double d = (o.center - tr.p_w).norm();
        if (d < walker_dist) walker_dist = d, walker = &o;
      }
    }
    if (nearest_surface <= match_gate_m) {
      result.true_track_ids.insert(tr.id);
      if (walker != nullptr && world::World::separation(*walker, tr.p_w) <= match_gate_m) {
        const TrackError e{tr.id, walker->id, (tr.p_w - walker->center).norm(),
                           (tr.v_w - walker->velocity).norm(), tr.updated};
        (tr.updated ? result.track_pos_err_m : result.coast_pos_err_m).push_back(e.pos_err_m);
        (tr.updated ? result.track_vel_err_mps : result.coast_vel_err_mps).push_back(e.vel_err_mps);
        if (frame_errors) frame_errors->push_back(e);
      }
      continue;
    }
    const bool near_wall =
        workspace != nullptr &&
        std::min((tr.p_w - workspace->min_w).minCoeff(), (workspace->max_w - tr.p_w).minCoeff()) <=
            match_gate_m;
    if (!near_wall) result.false_track_ids.insert(tr.id);
  }
}

void RunMonitor::on_tracks(double t_s, const std::vector<TrackSample>& tracks) {
  world_.obstacles_at(t_s, obstacles_);
  const WorkspaceBounds bounds{world_.scenario().bounds_min, world_.scenario().bounds_max};
  score_tracks(obstacles_, tracks, match_gate_m, &bounds, result_);
}

bool RunMonitor::check_goal(double t_s, const Vec3& p_w) {
  if (result_.goal_reached) return true;
  const world::Scenario& s = world_.scenario();
  if ((p_w - s.mav.goal).norm() > s.mav.goal_tolerance_m) return false;
  result_.goal_reached = true;
  result_.time_to_goal_s = t_s;
  return true;
}

}  // namespace dodge::harness
