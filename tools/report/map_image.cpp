#include "report/map_image.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <stdexcept>
#include <string_view>

#include "dpslam/io/atomic_file.hpp"

namespace dpslam::report {

void WriteMapPng(const OccupancyImage& image, const std::vector<MapOverlay>& overlays,
                 const std::filesystem::path& png_path, int scale) {
  scale = std::max(1, scale);
  const int width = std::max(1, image.width);
  const int height = std::max(1, image.height);
  cv::Mat grey(height, width, CV_8UC1, cv::Scalar(OccupancyImage::kUnknown));
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) grey.at<std::uint8_t>(row, col) = image.at(col, row);
  }
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  if (scale > 1) cv::resize(colour, colour, cv::Size(), scale, scale, cv::INTER_NEAREST);
  auto to_pixel = [&](const Pose2& pose) {
    const double col = (pose.x - image.origin_x_m) / image.resolution_m;
    const double row = image.height - (pose.y - image.origin_y_m) / image.resolution_m;
    return cv::Point(static_cast<int>(std::lround(col * scale)),
                     static_cast<int>(std::lround(row * scale)));
  };
  for (const MapOverlay& overlay : overlays) {
    if (overlay.path.empty()) continue;
    const cv::Scalar bgr(overlay.rgb[2], overlay.rgb[1], overlay.rgb[0]);
    std::vector<cv::Point> points;
    for (const Pose2& pose : overlay.path) points.push_back(to_pixel(pose));
    cv::polylines(colour, points, false, bgr, overlay.thickness_px, cv::LINE_AA);
    cv::circle(colour, points.back(), 3 * overlay.thickness_px, bgr, cv::FILLED);
  }
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", colour, png)) {
    throw std::runtime_error("cannot encode PNG for " + png_path.string());
  }
  WriteFileAtomically(png_path,
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                      true);
}

}  // namespace dpslam::report
