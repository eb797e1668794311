#include "dodge/port/camera_config.hpp"

#include <cmath>

#include "dodge/math/angles.hpp"
#include "dodge/math/rotation.hpp"
#include "dodge/params/yaml_reader.hpp"
#include "dodge/port/atomic_file.hpp"
#include "dodge/port/csv_writer.hpp"

namespace dodge::port {

CameraConfig read_camera_config(const std::string& path) {
  params::MapReader r(params::load_yaml_file(path), path, "");
  CameraConfig c;
  c.width = r.integer("width", 0);
  c.height = r.integer("height", 0);
  c.intrinsics.fx = r.number("fx");
  c.intrinsics.fy = r.number("fy");
  c.intrinsics.cx = r.number("cx");
  c.intrinsics.cy = r.number("cy");
  c.depth_scale_m = r.number("depth_scale", c.depth_scale_m);
  c.rate_hz = r.number("rate_hz", 0.0);
  r.require(r.has("width") && c.width > 0 && c.width <= kMaxImageWidth, "width",
            "required, in 1.." + std::to_string(kMaxImageWidth));
  r.require(r.has("height") && c.height > 0 && c.height <= kMaxImageHeight, "height",
            "required, in 1.." + std::to_string(kMaxImageHeight));
  r.require(c.intrinsics.fx > 0.0, "fx", "must be > 0");
  r.require(c.intrinsics.fy > 0.0, "fy", "must be > 0");
  r.require(c.depth_scale_m > 0.0, "depth_scale", "must be > 0 (metres per unit)");
  r.require(c.rate_hz >= 0.0, "rate_hz", "must be >= 0");
  if (r.has("camera_to_body")) {
    params::MapReader t = r.map("camera_to_body");
    const Vec3 rpy = t.vec3("rpy_deg", Vec3::Zero());
    c.t_bc = t.vec3("translation_m", Vec3::Zero());
    c.q_bc = quaternion_from_euler(
        EulerZyx{deg_to_rad(rpy.x()), deg_to_rad(rpy.y()), deg_to_rad(rpy.z())});
    t.finish();
  } else {
    r.map_or_empty("camera_to_body");
  }
  r.finish();
  return c;
}

void write_camera_config(const std::string& path, const CameraConfig& c) {
  AtomicFile f(path);
  const EulerZyx e = euler_from_quaternion(c.q_bc);
  f.stream() << "# dodge replay layout: camera of depth/NNNNNN.png (see harness/README.md)\n"
             << "width: " << c.width << "\nheight: " << c.height
             << "\nfx: " << format_number(c.intrinsics.fx)
             << "\nfy: " << format_number(c.intrinsics.fy)
             << "\ncx: " << format_number(c.intrinsics.cx)
             << "\ncy: " << format_number(c.intrinsics.cy)
             << "\ndepth_scale: " << format_number(c.depth_scale_m)
             << "\nrate_hz: " << format_number(c.rate_hz) << "\ncamera_to_body:\n  rpy_deg: ["
             << format_number(rad_to_deg(e.roll)) << ", " << format_number(rad_to_deg(e.pitch))
             << ", " << format_number(rad_to_deg(e.yaw)) << "]\n  translation_m: ["
             << format_number(c.t_bc.x()) << ", " << format_number(c.t_bc.y()) << ", "
             << format_number(c.t_bc.z()) << "]\n";
  f.commit();
}

PoseEstimate camera_pose(const PoseEstimate& body, const CameraConfig& config) {
  PoseEstimate cam = body;
  cam.p_w = body.p_w + body.q_wb * config.t_bc;
  cam.q_wb = body.q_wb * config.q_bc;  // unit times unit; no renormalising, so an identity mount keeps the pose bit-exact
  return cam;
}

}  // namespace dodge::port
