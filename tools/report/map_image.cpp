#include "report/map_image.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "report/plot_canvas.hpp"

namespace dpslam::report {


std::vector<std::uint8_t> DrawMapPng(const OccupancyImage& image,
                                     const std::vector<MapOverlay>& overlays,
                                     const std::string& title, int min_side_px) {
  if (image.width <= 0 || image.height <= 0) {
    cv::Mat empty(120, 400, CV_8UC3, kWhite);
    Title(empty, title);
    Text(empty, "empty map: no cell was observed", {20, 70});
    return EncodePng(empty);
  }
  const int scale = std::max(1, static_cast<int>(std::ceil(static_cast<double>(min_side_px) /
                                                           std::max(image.width, image.height))));
  const double px_per_m = scale / image.resolution_m;
  std::vector<LegendEntry> legend;
  for (const MapOverlay& o : overlays) {
    legend.push_back({o.label, cv::Scalar(o.rgb[2], o.rgb[1], o.rgb[0]), LegendEntry::Mark::kLine,
                      Marker::kCircle, std::max(2, o.thickness_px)});
  }
  if (!overlays.empty()) {
    legend.push_back({"start", kAxis, LegendEntry::Mark::kMarker, Marker::kCircle});
    legend.push_back({"end", kAxis, LegendEntry::Mark::kMarker, Marker::kSquare});
  }
  legend.push_back({"wall", kBlack, LegendEntry::Mark::kSwatch});
  legend.push_back({"free", kWhite, LegendEntry::Mark::kSwatch});
  legend.push_back({"unknown", cv::Scalar(205, 205, 205), LegendEntry::Mark::kSwatch});
  const int map_w = image.width * scale, map_h = image.height * scale;
  const int left = 56, top = 34, right = 16, axis_h = 44, scale_h = 30;
  const int canvas_w = std::max(left + map_w + right, 520);
  const int legend_h = LegendStripHeight(legend, canvas_w - left - right);
  cv::Mat picture(top + map_h + axis_h + scale_h + legend_h, canvas_w, CV_8UC3, kWhite);

  cv::Mat grey(image.height, image.width, CV_8UC1);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) grey.at<std::uint8_t>(row, col) = image.at(col, row);
  }
  cv::Mat colour;
  cv::cvtColor(grey, colour, cv::COLOR_GRAY2BGR);
  if (scale > 1) cv::resize(colour, colour, cv::Size(), scale, scale, cv::INTER_NEAREST);
  colour.copyTo(picture(cv::Rect(left, top, map_w, map_h)));

  // Metre axes: the map's world frame, image row 0 at the top (origin at the lower left).
  const Axes axes{cv::Rect(left, top, map_w, map_h), image.origin_x_m,
                  image.origin_x_m + image.width * image.resolution_m, image.origin_y_m,
                  image.origin_y_m + image.height * image.resolution_m};
  const double step = NiceStep(std::max(axes.x1 - axes.x0, axes.y1 - axes.y0),
                               std::max(2, std::max(map_w, map_h) / 100));
  for (double x = std::ceil(axes.x0 / step) * step; x <= axes.x1; x += step) {
    const int u = static_cast<int>(std::lround(axes.ToPixel(x, axes.y0).x));
    cv::line(picture, {u, top + map_h}, {u, top + map_h + 5}, kAxis, 1);
    const std::string label = TickLabel(x, step);
    Text(picture, label, {u - TextSize(label).width / 2, top + map_h + 20});
  }
  for (double y = std::ceil(axes.y0 / step) * step; y <= axes.y1; y += step) {
    const int v = static_cast<int>(std::lround(axes.ToPixel(axes.x0, y).y));
    cv::line(picture, {left - 5, v}, {left, v}, kAxis, 1);
    const std::string label = TickLabel(y, step);
    Text(picture, label, {left - 8 - TextSize(label).width, v + 5});
  }
  cv::rectangle(picture, axes.area, kAxis, 1);
  Text(picture, "x [m]", {left + map_w - TextSize("x [m]").width, top + map_h + 38});
  Text(picture, "y [m]", {4, top - 8});

  for (const MapOverlay& o : overlays) {
    if (o.path.empty()) continue;
    const cv::Scalar bgr(o.rgb[2], o.rgb[1], o.rgb[0]);
    std::vector<cv::Point> points;
    for (const Pose2& pose : o.path) points.push_back(axes.Fixed(pose.x, pose.y));
    cv::polylines(picture, points, false, bgr, o.thickness_px, cv::LINE_AA, 4);
    auto pixel = [&](const Pose2& p) {
      const cv::Point2d q = axes.ToPixel(p.x, p.y);
      return cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
    };
    DrawMarker(picture, pixel(o.path.front()), Marker::kCircle, cv::Scalar(40, 160, 40), 8, 2);
    DrawMarker(picture, pixel(o.path.back()), Marker::kSquare, bgr, 7, 2);
  }
  // Scale bar of a round length near a fifth of the map's width.
  const double bar_m = NiceStep((axes.x1 - axes.x0) / 5.0, 1);
  const int bar_px = static_cast<int>(std::lround(bar_m * px_per_m));
  const cv::Point bar(left, top + map_h + axis_h + 12);
  cv::line(picture, bar, {bar.x + bar_px, bar.y}, kBlack, 3);
  cv::line(picture, {bar.x, bar.y - 5}, {bar.x, bar.y + 5}, kBlack, 2);
  cv::line(picture, {bar.x + bar_px, bar.y - 5}, {bar.x + bar_px, bar.y + 5}, kBlack, 2);
  Text(picture, TickLabel(bar_m, bar_m) + " m", {bar.x + bar_px + 8, bar.y + 5});
  DrawLegendStrip(picture, legend,
                  {left, top + map_h + axis_h + scale_h, canvas_w - left - right, legend_h});
  Title(picture, title);
  return EncodePng(picture);
}

void WriteMapPng(const OccupancyImage& image, const std::vector<MapOverlay>& overlays,
                 const std::filesystem::path& png_path, const std::string& title) {
  WritePngFile(png_path, DrawMapPng(image, overlays, title));
}

}  // namespace dpslam::report
