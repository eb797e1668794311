#include "dodge/harness/replay_viz.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace dodge::harness {
namespace {

constexpr double kMaxShownDepthM = 6.0;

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
  cv::Mat both;
  cv::hconcat(left, right, both);
  const std::string partial = path + ".partial.png";
  if (!cv::imwrite(partial, both) || std::rename(partial.c_str(), path.c_str()) != 0)
    throw std::runtime_error(path + ": cannot write overlay");
}

}  // namespace dodge::harness
