#pragma once
// Pipeline: the one object a port or the harness calls (docs/design.md "Data flow"). It owns the
// U-depth detector, the tracker, the static map and the chance-constrained MPC.
//
//   Pipeline pipeline(params);                        // ~8 MB: static storage or the heap
//   pipeline.on_depth(frame, pose);                   // every depth frame (60 Hz)
//   pipeline.on_control(t, state, goal, &command);    // every MPC step (60 ms)
//
// on_depth: detections (UDepthDetector::detect) and tracks (Tracker::update) from one frame and the
// camera pose it was taken at (a detection lying on the map's structure cells is a piece of a wall:
// not tracked, StaticMap::mapped_structure_fraction), then the static map (StaticMap::update: structure footprints from
// the U-map and the static tracks) and the known-free space (FreeSpace::update, with
// free_space.enabled too) when params().map.enabled. on_control: the K most relevant tracks
// predicted over the horizon from time t (Tracker::select_relevant, ranked against the last plan;
// with the map enabled the moving ones first, settled static ones only in the slots left and
// never a piece of a mapped wall, whose slot goes to the next track:
// StaticMap::structure_cells_around), the map's boxes within map.query_radius_m of the MAV
// (StaticMap::boxes_near), the MPC's waypoint toward the goal round the mapped obstacles, through
// space seen free where it can (RoutePlanner, when route.enabled), one MPC step avoiding both, the
// command and the plan. No clocks, threads or allocation; identical calls give bit-identical
// results. The command is always finite and within the input bounds, whatever the status.
#include "dodge/detect/detection.hpp"
#include "dodge/detect/detector_params.hpp"
#include "dodge/detect/u_depth_detector.hpp"
#include "dodge/map/free_space.hpp"
#include "dodge/map/static_map.hpp"
#include "dodge/map/static_map_params.hpp"
#include "dodge/map/route_planner.hpp"
#include "dodge/plan/cc_mpc.hpp"
#include "dodge/plan/mpc_params.hpp"
#include "dodge/prediction.hpp"
#include "dodge/sensor_model.hpp"
#include "dodge/status.hpp"
#include "dodge/track/tracker.hpp"
#include "dodge/track/tracker_params.hpp"
#include "dodge/types.hpp"

namespace dodge {

// Declared in pipeline_params.def. The components' range and FOV fields marked DODGE_DERIVED
// are set from camera (with_sensor), whatever they hold here.
struct PipelineParams {
#include "dodge/param/fields.inc"
#include "dodge/pipeline/pipeline_params.def"
#include "dodge/param/undef.inc"
};

template <class V, class P> param::IfParams<P, PipelineParams> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/pipeline/pipeline_params.def"
#include "dodge/param/undef.inc"
}

// The parameters with the components' range and FOV fields derived from camera: the
// detector's near_m and far_m, the tracker's fov_min_range_m and fov_max_range_m, the MPC's
// fov.range_m, the known-free space's max_range_m and, for a valid camera, the MPC's FOV
// half-angles (fov_from_camera).
PipelineParams with_sensor(const PipelineParams& params);

// Horizontal and vertical FOV half-angles of the depth image (the smaller side of the principal
// point: conservative), as eq. 16's side planes need them.
plan::FovParams fov_from_camera(const CameraIntrinsics& k, int width, int height,
                                const plan::FovParams& base);

// Ok when camera and every component's parameters, as derived (with_sensor), are valid.
Status validate(const PipelineParams& params);

struct PipelineInfo {
  Status depth_status = Status::NotReady;    // of the last on_depth
  Status detect_status = Status::NotReady;
  Status track_status = Status::NotReady;
  Status control_status = Status::NotReady;  // of the last on_control
  Status select_status = Status::NotReady;
  Status map_status = Status::NotReady;     // of the last StaticMap::update
  Status free_space_status = Status::NotReady;  // of the last FreeSpace::update
  Status statics_status = Status::NotReady; // of the last StaticMap::boxes_near
  long frames = 0;        // depth frames accepted
  long controls = 0;      // on_control calls
  int num_detections = 0;
  int num_structure_from_map = 0;  // of which kept from the tracker by the map (map.structure_from_map)
  int num_tracks = 0;
  int num_obstacles = 0;  // fed to the MPC in the last on_control
  int num_static_cells = 0;  // reported cells of the static map after the last frame
  int num_static_boxes = 0;  // static boxes near the MAV in the last on_control (with the frontier's)
  int num_frontier_boxes = 0;  // of which the known-free space's frontier (FreeSpace)
  Status route_status = Status::NotReady;   // of the last RoutePlanner::plan
  Vec3 waypoint_w = Vec3::Zero();  // the goal the MPC was given in the last on_control
};

class Pipeline {
 public:
  explicit Pipeline(const PipelineParams& params = PipelineParams{});
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Ok, or InvalidInput when the parameters (or a component's) failed validation; then every
  // on_depth is refused and every on_control brakes.
  Status init_status() const { return init_status_; }
  const PipelineParams& params() const { return params_; }

  // InvalidInput (nothing changes) for an invalid frame or pose, or a frame whose size is not
  // params().camera.width x height. Otherwise the detector's status (Ok, CapacityExceeded)
  // or the tracker's or the static map's when that is worse. With the map enabled, a pose
  // beyond kMaxStaticMapCoordinateM is InvalidInput too.
  Status on_depth(const DepthImageView& frame, const PoseEstimate& pose);

  // The MPC step at time t_s from the state estimate toward the goal; writes the command.
  // NotReady (braking command) before the first depth frame: the MPC never flies blind.
  // InvalidInput for a non-finite t_s or invalid state / goal (the MPC's fallback command).
  Status on_control(double t_s, const MavState& state, const Goal& goal, InputVector* command);

  void reset();

  const DetectionList& detections() const { return detections_; }
  const TrackList& tracks() const { return tracker_.tracks(); }
  const PredictedObstacleList& obstacles() const { return obstacles_; }
  const StaticBoxList& static_boxes() const { return statics_; }
  const StaticMap& static_map() const { return map_; }
  const FreeSpace& free_space() const { return free_space_; }
  const RoutePlanner& route() const { return route_; }
  const plan::MpcPlan& plan() const { return mpc_.plan(); }
  const plan::MpcInfo& mpc_info() const { return mpc_.info(); }
  const PipelineInfo& info() const { return info_; }
  const InputVector& command() const { return command_; }
  const UDepthDetector& detector() const { return detector_; }
  const Tracker& tracker() const { return tracker_; }
  const plan::CcMpc& mpc() const { return mpc_; }

 private:
  PipelineParams params_;
  Status init_status_ = Status::Ok;
  UDepthDetector detector_;
  Tracker tracker_;
  StaticMap map_;
  FreeSpace free_space_;
  RoutePlanner route_;
  plan::CcMpc mpc_;
  DetectionList detections_;
  DetectionList to_track_;  // this frame's detections less those on the map's structure
  PredictedObstacleList obstacles_;
  StaticBoxList statics_;
  MavPath mav_path_;
  InputVector command_ = InputVector::Zero();
  PipelineInfo info_;
};

}  // namespace dodge
