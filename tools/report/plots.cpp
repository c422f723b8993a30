#include "report/plots.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "dpeval/map_metrics.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "report/plot_canvas.hpp"

namespace dpslam::report {
namespace {

void DrawPath(cv::Mat& image, const Axes& axes, const PlotPath& path) {
  if (path.points_m.empty()) return;
  std::vector<cv::Point> points;
  points.reserve(path.points_m.size());
  for (const Point2& p : path.points_m) points.push_back(axes.Fixed(p.x, p.y));
  cv::polylines(image, points, false, Bgr(path.colour), path.thickness_px, cv::LINE_AA, 4);
  cv::circle(image, points.front(), 5 * 16, Bgr(path.colour), 2, cv::LINE_AA, 4);
}

void DrawDashedVertical(cv::Mat& image, int u, int top, int bottom, const cv::Scalar& colour) {
  for (int v = top; v < bottom; v += 9) {
    cv::line(image, {u, v}, {u, std::min(v + 5, bottom)}, colour, 1, cv::LINE_AA);
  }
}

// A distinct colour for the i-th event kind.
cv::Scalar KindColour(std::size_t i) {
  static constexpr Rgb kPalette[] = {{255, 127, 14}, {44, 160, 44},  {148, 103, 189},
                                     {140, 86, 75},  {227, 119, 194}, {188, 189, 34},
                                     {23, 190, 207}, {127, 127, 127}};
  return Bgr(kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]);
}

}  // namespace

std::vector<std::uint8_t> DrawTrajectoriesPng(const std::vector<PlotPath>& paths,
                                              const std::string& title, PlotSize size) {
  cv::Mat image(size.height_px, size.width_px, CV_8UC3, kWhite);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotPath& path : paths) {
    for (const Point2& p : path.points_m) {
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
    }
  }
  if (!std::isfinite(x0)) x0 = -1.0, x1 = 1.0, y0 = -1.0, y1 = 1.0;
  const cv::Rect area(70, 44, size.width_px - 70 - 20, size.height_px - 44 - 60);
  // Equal scale on both axes, the data centred, 5 % margin and at least 1 m of extent.
  const double pad = 0.05 * std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  const double metres_per_px = std::max((x1 - x0) / area.width, (y1 - y0) / area.height);
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  Axes axes{area, cx - 0.5 * metres_per_px * area.width, cx + 0.5 * metres_per_px * area.width,
            cy - 0.5 * metres_per_px * area.height, cy + 0.5 * metres_per_px * area.height};
  DrawGrid(image, axes, "x [m]", "y [m]");
  std::vector<LegendEntry> legend;
  for (const PlotPath& path : paths) {
    DrawPath(image, axes, path);
    legend.push_back({path.label, Bgr(path.colour)});
  }
  if (!paths.empty()) legend.push_back({"start", kAxis, LegendEntry::Mark::kCircle});
  DrawLegend(image, legend, {area.x + area.width - 6, area.y + 6});
  Title(image, title);
  return EncodePng(image);
}

std::vector<std::uint8_t> DrawErrorOverTimePng(const std::vector<ErrorSeries>& series,
                                               const std::vector<EventMark>& events,
                                               const std::string& title, PlotSize size) {
  cv::Mat image(size.height_px, size.width_px, CV_8UC3, kWhite);
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  double max_position = 0.0, max_heading = 0.0;
  for (const ErrorSeries& s : series) {
    for (const dpeval::PoseErrorSample& e : s.samples) {
      t0 = std::min(t0, e.timestamp_s);
      t1 = std::max(t1, e.timestamp_s);
      max_position = std::max(max_position, e.position_error_m);
      max_heading = std::max(max_heading, std::abs(e.heading_error_rad) * 180.0 / std::numbers::pi);
    }
  }
  for (const EventMark& e : events) {
    t0 = std::min(t0, e.time_s);
    t1 = std::max(t1, e.time_s);
  }
  if (!std::isfinite(t0)) t0 = 0.0, t1 = 1.0;
  if (t1 <= t0) t1 = t0 + 1.0;
  if (max_position <= 0.0) max_position = 0.01;
  if (max_heading <= 0.0) max_heading = 0.1;

  // Kinds in sorted order, each with its colour.
  std::map<std::string, std::size_t> kinds;
  for (const EventMark& e : events) kinds.emplace(e.kind, 0);
  std::size_t k = 0;
  for (auto& [kind, index] : kinds) index = k++;

  const int left = 70, right = 20, top = 44, gap = 56, bottom = 50;
  const int panel_h = (size.height_px - top - gap - bottom) / 2;
  const int panel_w = size.width_px - left - right;
  const Axes position{cv::Rect(left, top, panel_w, panel_h), 0.0, t1 - t0, 0.0,
                      max_position * 1.1};
  const Axes heading{cv::Rect(left, top + panel_h + gap, panel_w, panel_h), 0.0, t1 - t0,
                     -max_heading * 1.1, max_heading * 1.1};
  DrawGrid(image, position, "time [s]", "position error [m]");
  DrawGrid(image, heading, "time [s]", "heading error [deg]");
  for (const Axes* axes : {&position, &heading}) {
    for (const EventMark& e : events) {
      const int u = static_cast<int>(std::lround(axes->ToPixel(e.time_s - t0, 0.0).x));
      DrawDashedVertical(image, u, axes->area.y + 1, axes->area.y + axes->area.height - 1,
                         KindColour(kinds[e.kind]));
    }
  }
  const int zero_v = static_cast<int>(std::lround(heading.ToPixel(0.0, 0.0).y));
  cv::line(image, {heading.area.x, zero_v}, {heading.area.x + heading.area.width, zero_v}, kAxis,
           1);
  std::vector<LegendEntry> legend;
  for (const ErrorSeries& s : series) {
    std::vector<cv::Point> p_points, h_points;
    for (const dpeval::PoseErrorSample& e : s.samples) {
      p_points.push_back(position.Fixed(e.timestamp_s - t0, e.position_error_m));
      h_points.push_back(heading.Fixed(e.timestamp_s - t0, e.heading_error_rad * 180.0 / std::numbers::pi));
    }
    cv::polylines(image, p_points, false, Bgr(s.colour), 2, cv::LINE_AA, 4);
    cv::polylines(image, h_points, false, Bgr(s.colour), 2, cv::LINE_AA, 4);
    legend.push_back({s.label, Bgr(s.colour)});
  }
  for (const auto& [kind, index] : kinds) legend.push_back({kind, KindColour(index), LegendEntry::Mark::kDashed});
  DrawLegend(image, legend, {position.area.x + position.area.width - 6, position.area.y + 6});
  Title(image, title);
  return EncodePng(image);
}

std::vector<std::uint8_t> DrawMapOverTruthPng(const OccupancyImage& estimate,
                                              const OccupancyImage& truth,
                                              const Pose2& truth_T_estimate,
                                              const std::vector<PlotPath>& paths,
                                              int max_side_px) {
  if (truth.width <= 0 || truth.height <= 0 || estimate.width <= 0 || estimate.height <= 0) {
    throw std::invalid_argument("DrawMapOverTruthPng: empty map");
  }
  // The canvas covers the corners of both rasters in the truth frame.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto cover = [&](const OccupancyImage& image, const Pose2& frame_T_map) {
    const Pose2 frame_T_image =
        frame_T_map * Pose2{image.origin_x_m, image.origin_y_m, image.origin_yaw_rad};
    for (const Point2 corner : {Point2{0.0, 0.0}, Point2{image.width * image.resolution_m, 0.0},
                                Point2{0.0, image.height * image.resolution_m},
                                Point2{image.width * image.resolution_m,
                                       image.height * image.resolution_m}}) {
      const Point2 p = frame_T_image * corner;
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  };
  cover(truth, Pose2{});
  cover(estimate, truth_T_estimate);
  const double margin_m = 0.03 * std::max(x1 - x0, y1 - y0);
  x0 -= margin_m, x1 += margin_m, y0 -= margin_m, y1 += margin_m;
  const double pixel_m = std::max(x1 - x0, y1 - y0) / std::max(100, max_side_px);
  const int width = std::max(1, static_cast<int>(std::ceil((x1 - x0) / pixel_m)));
  const int height = std::max(1, static_cast<int>(std::ceil((y1 - y0) / pixel_m)));
  // Title strip above, legend panel to the right, scale bar strip below.
  const int title_h = 34, legend_w = 220, bottom_h = 36;
  cv::Mat image(title_h + height + bottom_h, width + legend_w, CV_8UC3, kWhite);
  cv::Mat canvas = image(cv::Rect(0, title_h, width, height));
  cv::rectangle(image, cv::Rect(0, title_h, width, height), kGrid, 1);

  // Layers sampled per canvas pixel, plus wall cells splatted forward so that thin walls
  // survive when a canvas pixel is larger than a map cell.
  enum : std::uint8_t { kKnown = 1, kTrueWall = 2, kEstWall = 4 };
  std::vector<std::uint8_t> layer(static_cast<std::size_t>(width) * height, 0);
  auto pixel_of = [&](const Point2& p, int& u, int& v) {
    u = static_cast<int>(std::floor((p.x - x0) / pixel_m));
    v = static_cast<int>(std::floor((y1 - p.y) / pixel_m));
    return u >= 0 && v >= 0 && u < width && v < height;
  };
  const Pose2 estimate_T_truth = truth_T_estimate.Inverse();
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const Point2 world{x0 + (u + 0.5) * pixel_m, y1 - (v + 0.5) * pixel_m};
      std::uint8_t& l = layer[static_cast<std::size_t>(v) * width + u];
      const dpeval::CellIndex t = dpeval::CellAt(truth, world);
      if (dpeval::Contains(truth, t) && dpeval::IsOccupied(truth, t.col, t.row)) l |= kTrueWall;
      const dpeval::CellIndex e = dpeval::CellAt(estimate, estimate_T_truth * world);
      if (dpeval::Contains(estimate, e) && dpeval::IsKnown(estimate, e.col, e.row)) {
        l |= kKnown;
        if (dpeval::IsOccupied(estimate, e.col, e.row)) l |= kEstWall;
      }
    }
  }
  auto splat = [&](const OccupancyImage& map, const Pose2& frame_T_map, std::uint8_t bit) {
    if (pixel_m < map.resolution_m) return;
    for (int row = 0; row < map.height; ++row) {
      for (int col = 0; col < map.width; ++col) {
        if (!dpeval::IsOccupied(map, col, row)) continue;
        int u = 0, v = 0;
        if (pixel_of(frame_T_map * dpeval::CellCenter(map, col, row), u, v)) {
          layer[static_cast<std::size_t>(v) * width + u] |= bit;
        }
      }
    }
  };
  splat(truth, Pose2{}, kTrueWall);
  splat(estimate, truth_T_estimate, kEstWall);

  const cv::Vec3b free_colour(236, 236, 236), true_colour(220, 140, 40), est_colour(40, 40, 220),
      both_colour(30, 30, 30);
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::uint8_t l = layer[static_cast<std::size_t>(v) * width + u];
      cv::Vec3b& px = canvas.at<cv::Vec3b>(v, u);
      if ((l & kTrueWall) && (l & kEstWall)) {
        px = both_colour;
      } else if (l & kEstWall) {
        px = est_colour;
      } else if (l & kTrueWall) {
        px = true_colour;
      } else if (l & kKnown) {
        px = free_colour;
      }
    }
  }
  for (const PlotPath& path : paths) {
    std::vector<cv::Point> points;
    for (const Point2& p : path.points_m) {
      points.push_back({static_cast<int>(std::lround((p.x - x0) / pixel_m * 16.0)),
                        static_cast<int>(std::lround((y1 - p.y) / pixel_m * 16.0))});
    }
    if (!points.empty()) {
      cv::polylines(canvas, points, false, Bgr(path.colour), path.thickness_px, cv::LINE_AA, 4);
    }
  }
  // A scale bar of a round length near a fifth of the width, below the map.
  const double bar_m = NiceStep((x1 - x0) / 5.0, 1);
  const int bar_px = static_cast<int>(std::lround(bar_m / pixel_m));
  const cv::Point bar_start(12, title_h + height + 22);
  cv::line(image, bar_start, {bar_start.x + bar_px, bar_start.y}, kBlack, 3);
  Text(image, TickLabel(bar_m, bar_m) + " m", {bar_start.x + bar_px + 8, bar_start.y + 5});

  auto scalar = [](const cv::Vec3b& c) { return cv::Scalar(c[0], c[1], c[2]); };
  std::vector<LegendEntry> legend = {
      {"true wall", scalar(true_colour), LegendEntry::Mark::kSwatch},
      {"estimated wall", scalar(est_colour), LegendEntry::Mark::kSwatch},
      {"both", scalar(both_colour), LegendEntry::Mark::kSwatch},
      {"seen free (estimate)", scalar(free_colour), LegendEntry::Mark::kSwatch}};
  for (const PlotPath& path : paths) legend.push_back({path.label, Bgr(path.colour)});
  DrawLegend(image, legend, {width + legend_w - 8, title_h});
  Title(image, "Estimated map over ground truth (aligned)");
  return EncodePng(image);
}

void WritePngFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& png) {
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                      true);
}

}  // namespace dpslam::report
