#include "dodge/pipeline/pipeline.hpp"

#include <cmath>

#include "dodge/math/symmetric.hpp"
#include "dodge/plan/fallback.hpp"
#include "dodge/validate.hpp"

namespace dodge {

namespace {
// A settled static track with at least kWallPieceCells of the map's structure cells in the
// ring from kWallPieceGapM beyond its footprint (past a pillar's own structure cells and the
// pose noise around them) to kWallPieceReachM is a piece of a wall that goes on beside it
// (structure_cells_around): a wall's 0.45 m in the ring holds 4 or more cells.
constexpr double kWallPieceGapM = 0.15;
constexpr double kWallPieceReachM = 0.6;
constexpr int kWallPieceCells = 4;

// Keeps those wall pieces out of the ranking (the map's boxes and faces hold the MAV off the
// wall), so their slots go to the next tracks.
class WallPieceExclusion final : public TrackExclusion {
 public:
  WallPieceExclusion(const StaticMap& map, double settled_age_s)
      : map_(map), settled_age_s_(settled_age_s) {}
  bool excludes(const Track& track) const override {
    if (!settled_static(track, settled_age_s_)) return false;
    const double half_m = 0.5 * track.x.segment<2>(kTrackS).maxCoeff();
    return map_.structure_cells_around(track.x.segment<3>(kTrackP), half_m + kWallPieceGapM,
                                       half_m + kWallPieceReachM) >= kWallPieceCells;
  }

 private:
  const StaticMap& map_;
  double settled_age_s_;
};
}  // namespace

plan::FovParams fov_from_camera(const CameraIntrinsics& k, int width, int height,
                                const plan::FovParams& base) {
  plan::FovParams fov = base;
  // Pixel centres run from 0 to width - 1; the image edge is half a pixel further out.
  const double left = k.cx + 0.5, right = width - 0.5 - k.cx;
  const double top = k.cy + 0.5, bottom = height - 0.5 - k.cy;
  fov.half_angle_horizontal_rad = std::atan(std::fmin(left, right) / k.fx);
  fov.half_angle_vertical_rad = std::atan(std::fmin(top, bottom) / k.fy);
  return fov;
}

PipelineParams with_sensor(const PipelineParams& params) {
  PipelineParams p = params;
  const SensorModel& s = p.camera;
  p.detector.near_m = s.min_range_m;
  p.detector.far_m = s.max_range_m;
  p.tracker.fov_min_range_m = s.min_range_m;
  p.tracker.fov_max_range_m = s.max_range_m;
  p.mpc.fov.range_m = s.max_range_m;
  p.free_space.max_range_m = s.max_range_m;
  if (validate(s.intrinsics()) == Status::Ok && s.width > 0 && s.height > 0)
    p.mpc.fov = fov_from_camera(s.intrinsics(), s.width, s.height, p.mpc.fov);
  return p;
}

Status validate(const PipelineParams& params) {
  if (validate(params.camera) != Status::Ok) return Status::InvalidInput;
  const PipelineParams p = with_sensor(params);
  if (validate(p.detector) != Status::Ok || validate(p.tracker) != Status::Ok ||
      validate(p.map) != Status::Ok || validate(p.free_space) != Status::Ok ||
      validate(p.route) != Status::Ok)
    return Status::InvalidInput;
  return plan::validate(p.mpc);
}

Pipeline::Pipeline(const PipelineParams& params)
    : params_(with_sensor(params)),
      init_status_(validate(params)),
      detector_(params_.detector),
      tracker_(params_.tracker),
      map_(params_.map),
      free_space_(params_.free_space),
      route_(params_.route),
      mpc_(params_.mpc) {
  if (detector_.configuration_status() != Status::Ok || tracker_.init_status() != Status::Ok ||
      map_.init_status() != Status::Ok || free_space_.init_status() != Status::Ok ||
      route_.init_status() != Status::Ok ||
      mpc_.init_status() != Status::Ok)
    init_status_ = Status::InvalidInput;
}

void Pipeline::reset() {
  tracker_.reset();
  map_.reset();
  free_space_.reset();
  route_.reset();
  mpc_.reset();
  detections_.clear();
  obstacles_.clear();
  statics_.clear();
  command_.setZero();
  info_ = PipelineInfo{};
}

Status Pipeline::on_depth(const DepthImageView& frame, const PoseEstimate& pose) {
  if (init_status_ != Status::Ok) return info_.depth_status = Status::InvalidInput;
  if (validate(frame) != Status::Ok || validate(pose) != Status::Ok ||
      frame.width != params_.camera.width || frame.height != params_.camera.height)
    return info_.depth_status = Status::InvalidInput;
  // The map's range, checked before the tracker changes anything.
  if (params_.map.enabled && !(std::fabs(pose.p_w.x()) <= kMaxStaticMapCoordinateM &&
                               std::fabs(pose.p_w.y()) <= kMaxStaticMapCoordinateM))
    return info_.depth_status = Status::InvalidInput;
  // The detector and tracker validate again and change nothing on InvalidInput.
  DetectionList found;
  const Status ds = detector_.detect(frame, params_.camera.intrinsics(), pose, found);
  info_.detect_status = ds;
  if (ds == Status::InvalidInput) return info_.depth_status = ds;
  // The map as the previous frames left it: a piece of a wall it holds, cut by the image's
  // side, is not a person, and the tracker does not get it; the map refreshes the cells it lies
  // on with it. A pillar cut only at the top and bottom stays a track: its chance rows keep
  // the MAV farther from where a person may step out than the map's faces.
  info_.num_structure_from_map = 0;
  to_track_.clear();
  for (Detection& d : found) {
    d.on_mapped_structure =
        params_.map.enabled && params_.map.structure_from_map && !d.structure &&
        (d.cut.left || d.cut.right) &&
        map_.mapped_structure_fraction(d, params_.camera.intrinsics(), detector_.u_map(),
                                       detector_.depth_bins(), pose) >=
            params_.map.structure_from_map_fraction;
    if (d.on_mapped_structure)
      ++info_.num_structure_from_map;
    else
      to_track_.push_back(d);
  }
  const Status ts =
      tracker_.update(to_track_, pose, params_.camera.intrinsics(), params_.camera.width,
                      params_.camera.height);
  info_.track_status = ts;
  if (ts == Status::InvalidInput) return info_.depth_status = ts;
  Status ms = Status::Ok;
  if (params_.map.enabled) {
    // After the tracker: its static tracks of this frame go into the map.
    ms = map_.update(frame, params_.camera.intrinsics(), detector_.u_map(), detector_.depth_bins(), found,
                     tracker_.tracks(), pose);
    info_.map_status = ms;
    info_.num_static_cells = map_.info().num_reported;
    if (params_.free_space.enabled) {
      const Status fs = free_space_.update(frame, params_.camera.intrinsics(), pose);
      info_.free_space_status = fs;
      if (fs != Status::Ok && ms == Status::Ok) ms = fs;
    }
  }
  detections_ = found;
  ++info_.frames;
  info_.num_detections = found.size();
  info_.num_tracks = tracker_.tracks().size();
  return info_.depth_status = (ds != Status::Ok ? ds : (ts != Status::Ok ? ts : ms));
}

Status Pipeline::on_control(double t_s, const MavState& state, const Goal& goal,
                            InputVector* command) {
  ++info_.controls;
  const plan::MpcParams& mp = params_.mpc;
  obstacles_.clear();
  statics_.clear();
  info_.num_static_boxes = 0;
  if (init_status_ != Status::Ok || info_.frames == 0 || !std::isfinite(t_s)) {
    const Status s = init_status_ != Status::Ok || !std::isfinite(t_s) ? Status::InvalidInput
                                                                       : Status::NotReady;
    // The MPC is not run: brake on the state if it is usable, else level and hold.
    command_ = validate(state) == Status::Ok ? plan::braking_command(state.x, mp.limits)
                                             : InputVector::Zero();
    command_ = plan::clamp_command(command_, mp.limits);
    *command = command_;
    info_.num_obstacles = 0;
    return info_.control_status = s;
  }
  // Rank the tracks against where the MAV will be: the last plan, one stage on, else the state.
  mav_path_.clear();
  if (mpc_.has_plan() && validate(state) == Status::Ok) {
    const plan::MpcPlan& p = mpc_.plan();
    for (int k = 0; k <= mp.num_stages; ++k)
      mav_path_.push_back(p.x[k + 1 <= p.num_stages ? k + 1 : p.num_stages].segment<3>(kPx));
  } else {
    mav_path_.push_back(all_finite(state.x) ? Vec3(state.x.segment<3>(kPx)) : Vec3::Zero());
  }
  // With the map on, settled static tracks are in its boxes too: the K slots go to the movers
  // first and the settled static tracks fill what is left (their chance rows and potential
  // keep the MAV farther from a pillar a person may step out from than the map's faces), but
  // a piece of a mapped wall is left to the map and its slot to the next track.
  const RelevantTracks which =
      params_.map.enabled ? RelevantTracks::DynamicFirst : RelevantTracks::All;
  const WallPieceExclusion wall_pieces(map_, params_.map.track_min_static_age_s);
  info_.select_status = tracker_.select_relevant(
      t_s, mp.num_stages, mp.dt_s, mav_path_, params_.tracker.num_relevant, obstacles_, which,
      params_.map.track_min_static_age_s, params_.map.enabled ? &wall_pieces : nullptr);
  if (info_.select_status != Status::Ok) obstacles_.clear();
  info_.num_obstacles = obstacles_.size();
  if (params_.map.enabled) {
    // Around where the MAV is now (its state, else where the ranking put it).
    const Vec3 here = all_finite(state.x) ? Vec3(state.x.segment<3>(kPx)) : mav_path_[0];
    info_.statics_status = map_.boxes_near(here, params_.map.query_radius_m, &statics_);
    if (info_.statics_status == Status::InvalidInput) statics_.clear();
    const FreeSpaceParams& fp = params_.free_space;
    if (fp.enabled && fp.constrain_mpc) {
      // The frontier of the seen-free space: the MPC flies where the camera has seen.
      const int mapped = statics_.size();
      const Status fs = free_space_.frontier_boxes_near(
          here, fp.frontier_radius_m, fp.frontier_half_height_m, fp.max_frontier_boxes, &statics_);
      info_.num_frontier_boxes = statics_.size() - mapped;
      if (fs != Status::Ok && info_.statics_status == Status::Ok) info_.statics_status = fs;
    }
    info_.num_static_boxes = statics_.size();
  }
  // The MPC flies toward the route's waypoint; an invalid state or goal goes to the MPC as it
  // is (its validation answers it).
  Goal target = goal;
  if (params_.map.enabled && params_.route.enabled && all_finite(state.x) &&
      all_finite(goal.p_w)) {
    Vec3 waypoint = goal.p_w;
    info_.route_status =
        route_.plan(map_, state.x.segment<3>(kPx), goal.p_w, &waypoint,
                    params_.free_space.enabled ? &free_space_ : nullptr);
    if (info_.route_status == Status::Ok && waypoint != goal.p_w) {
      target.p_w = waypoint;
      target.has_yaw = false;  // the goal's yaw is for the goal, not for a waypoint
      // The camera on the way round: with the plan's direction of motion as the reference,
      // the FOV rows keep the plan where the camera looks and the camera looks where the plan
      // goes, and a door off that line is never turned to.
      target.look_toward = route_.params().look_toward_waypoint;
    }
  }
  info_.waypoint_w = target.p_w;
  const Status s = mpc_.step(state, target, obstacles_, statics_, &command_);
  *command = command_;
  return info_.control_status = s;
}

}  // namespace dodge
