#include "dodge/harness/replay_viz.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <vector>

namespace dodge::harness {
namespace {

constexpr double kMaxShownDepthM = 6.0;
// The top view shows this far around the MAV, in metres (the map's query radius is 4 m).
constexpr double kTopViewHalfWidthM = 6.0;

cv::Mat colour_depth(const DepthImageView& d) {
  cv::Mat grey(d.height, d.width, CV_8UC1);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      const double m = d.at(u, v) * 1e-3;
      grey.at<std::uint8_t>(v, u) =
          d.at(u, v) == 0 ? 0 : static_cast<std::uint8_t>(255.0 - std::min(m / kMaxShownDepthM, 1.0) * 254.0);
    }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), grey == 0);  // no data: black
  return colour;
}

cv::Mat u_map_image(const UDepthDetector& det, int height) {
  const UDepthMap& map = det.u_map();
  const int cols = std::max(map.columns(), 1), bins = std::max(map.bins(), 1);
  cv::Mat img(bins, cols, CV_8UC3, cv::Scalar(0, 0, 0));
  int peak = 1;
  for (int c = 0; c < map.columns(); ++c)
    for (int b = 0; b < map.bins(); ++b) peak = std::max(peak, map.count(c, b));
  for (int c = 0; c < map.columns(); ++c)
    for (int b = 0; b < map.bins(); ++b) {
      const int g = static_cast<int>(255.0 * std::sqrt(map.count(c, b) / static_cast<double>(peak)));
      img.at<cv::Vec3b>(b, c) = map.is_poi(c, b) ? cv::Vec3b(0, 0, 255) : cv::Vec3b(g, g, g);
    }
  cv::Mat big;
  const double scale = static_cast<double>(height) / bins;
  cv::resize(img, big, cv::Size(std::max(1, static_cast<int>(cols * scale)), height), 0, 0,
             cv::INTER_NEAREST);
  const PoiGrouping& regions = det.poi_regions();
  for (int i = 0; i < regions.region_count(); ++i) {
    const URegion& r = regions.region(i);
    cv::rectangle(big, cv::Point(static_cast<int>(r.col_left * scale), static_cast<int>(r.bin_top * scale)),
                  cv::Point(static_cast<int>((r.col_right + 1) * scale), static_cast<int>((r.bin_bottom + 1) * scale)),
                  cv::Scalar(0, 255, 0), 1);
  }
  cv::putText(big, "U-depth map (rows: depth bins, near at top; red: POI)", cv::Point(5, 15),
              cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  return big;
}

// The static map seen from above, x up and y to the left as in W, centred on the camera: the
// reported cells light grey, the ones not reported yet (fewer than min_hits) dark grey, the
// boxes handed to the MPC in the last on_control outlined in orange, the tracks as dots, the
// camera as a triangle along its optical axis.
cv::Mat top_view_image(const Pipeline& pipeline, const PoseEstimate& pose, int height) {
  cv::Mat img(height, height, CV_8UC3, cv::Scalar(30, 30, 30));
  const double px_per_m = height / (2.0 * kTopViewHalfWidthM);
  const Vec3 c = pose.p_w;
  const auto to_px = [&](double x_w, double y_w) {
    return cv::Point(static_cast<int>(height / 2.0 - (y_w - c.y()) * px_per_m),
                     static_cast<int>(height / 2.0 - (x_w - c.x()) * px_per_m));
  };
  const StaticMap& map = pipeline.static_map();
  for (int slot = 0; slot < map.slot_count(); ++slot) {
    const StaticCell& cell = map.slot(slot);
    if (!cell.occupied) continue;
    const StaticBox b = map.box_of(cell, slot);
    const cv::Scalar grey = map.reported(cell) ? cv::Scalar(200, 200, 200) : cv::Scalar(90, 90, 90);
    cv::rectangle(img, to_px(b.max_w.x(), b.max_w.y()), to_px(b.min_w.x(), b.min_w.y()), grey, -1);
  }
  for (const StaticBox& b : pipeline.static_boxes())
    cv::rectangle(img, to_px(b.max_w.x(), b.max_w.y()), to_px(b.min_w.x(), b.min_w.y()),
                  cv::Scalar(0, 140, 255), 1);
  for (const Track& tr : pipeline.tracks())
    cv::circle(img, to_px(tr.p_w().x(), tr.p_w().y()), 4,
               tr.confirmed() ? cv::Scalar(0, 255, 255) : cv::Scalar(180, 180, 180), -1);
  const Vec3 ahead = pose.q_wb.toRotationMatrix().col(0);
  const Vec3 left = pose.q_wb.toRotationMatrix().col(1);
  const cv::Point tri[3] = {to_px(c.x() + 0.5 * ahead.x(), c.y() + 0.5 * ahead.y()),
                            to_px(c.x() + 0.2 * left.x(), c.y() + 0.2 * left.y()),
                            to_px(c.x() - 0.2 * left.x(), c.y() - 0.2 * left.y())};
  cv::fillConvexPoly(img, tri, 3, cv::Scalar(255, 120, 0));
  char label[96];
  std::snprintf(label, sizeof label, "static map: %d cells (%d reported), %d boxes to the MPC",
                map.info().num_cells, map.info().num_reported, pipeline.static_boxes().size());
  cv::putText(img, label, cv::Point(5, 15), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  std::snprintf(label, sizeof label, "top view, x up, %.0f m across", 2.0 * kTopViewHalfWidthM);
  cv::putText(img, label, cv::Point(5, 30), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1);
  return img;
}

}  // namespace

void write_overlay(const std::string& path, const DepthImageView& depth,
                   const CameraIntrinsics& k, const PoseEstimate& pose, const Pipeline& pipeline) {
  cv::Mat left = colour_depth(depth);
  for (const Detection& d : pipeline.detections())
    cv::rectangle(left, cv::Point(d.u_left, d.v_top), cv::Point(d.u_right, d.v_bottom),
                  d.structure ? cv::Scalar(128, 128, 128) : cv::Scalar(255, 255, 255), 2);
  const Mat3 r_bw = pose.q_wb.toRotationMatrix().transpose();
  for (const Track& tr : pipeline.tracks()) {
    const Vec3 p_b = r_bw * (tr.p_w() - pose.p_w);
    if (p_b.x() <= 0.1) continue;  // behind the camera
    const int u = static_cast<int>(k.cx - k.fx * p_b.y() / p_b.x());
    const int v = static_cast<int>(k.cy - k.fy * p_b.z() / p_b.x());
    const cv::Scalar colour = tr.confirmed() ? cv::Scalar(0, 255, 255) : cv::Scalar(180, 180, 180);
    cv::circle(left, cv::Point(u, v), 4, colour, -1);
    char label[64];
    std::snprintf(label, sizeof label, "#%d %.1f m/s", tr.id, tr.v_w().head<2>().norm());
    cv::putText(left, label, cv::Point(u + 6, v - 6), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1);
  }
  char title[96];
  std::snprintf(title, sizeof title, "t = %.3f s   depth 0-%.0f m (black: no data)", depth.t_s, kMaxShownDepthM);
  cv::putText(left, title, cv::Point(5, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1);
  cv::Mat right = u_map_image(pipeline.detector(), left.rows);
  cv::Mat top = top_view_image(pipeline, pose, left.rows);
  cv::Mat both;
  cv::hconcat(std::vector<cv::Mat>{left, right, top}, both);
  const std::string partial = path + ".partial.png";
  if (!cv::imwrite(partial, both) || std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot write overlay");
}

}  // namespace dodge::harness
