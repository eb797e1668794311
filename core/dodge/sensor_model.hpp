#pragma once
// The depth camera as the pipeline knows it: intrinsics, image size and usable range, declared
// once in sensor_model.def. The detector's depth range, the tracker's field of view and the
// MPC's FOV planes (eq. 16) are derived from it (PipelineParams, pipeline.cpp), so they cannot
// disagree.
#include "dodge/capacity.hpp"
#include "dodge/detect/detect_capacity.hpp"
#include "dodge/param/table.hpp"
#include "dodge/status.hpp"
#include "dodge/types.hpp"

namespace dodge {

struct SensorModel {
#include "dodge/param/fields.inc"
#include "dodge/sensor_model.def"
#include "dodge/param/undef.inc"

  CameraIntrinsics intrinsics() const { return CameraIntrinsics{fx, fy, cx, cy}; }
  void set_intrinsics(const CameraIntrinsics& k) {
    fx = k.fx;
    fy = k.fy;
    cx = k.cx;
    cy = k.cy;
  }
};

template <class V, class P> param::IfParams<P, SensorModel> visit_params(V& v, P& p) {
#include "dodge/param/visit.inc"
#include "dodge/sensor_model.def"
#include "dodge/param/undef.inc"
}

// Ok when every field is in its declared range, min_range_m < max_range_m and the principal
// point is inside the image (both FOV half-angles positive); else InvalidInput.
Status validate(const SensorModel& sensor);

}  // namespace dodge
