#include "report/plots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>

#include "dpeval/map_metrics.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "report/plot_canvas.hpp"

namespace dpslam::report {
namespace {


// Kinds with more events than this are drawn as ticks along the top of time plots, not lines.
constexpr std::size_t kManyEvents = 30;

void DrawDashedVertical(cv::Mat& image, int u, int top, int bottom, const cv::Scalar& colour,
                        int thickness = 1) {
  for (int v = top; v < bottom; v += 9) {
    cv::line(image, {u, v}, {u, std::min(v + 5, bottom)}, colour, thickness, cv::LINE_AA);
  }
}

// The legend entries of the marks' kinds, in a fixed order.
std::vector<LegendEntry> MarkLegend(const std::set<std::string>& kinds) {
  std::vector<LegendEntry> legend;
  for (const std::string& kind : kinds) {
    const KindStyle style = StyleOfKind(kind);
    legend.push_back({kind == "lost" ? "lost track" : kind, style.colour,
                      LegendEntry::Mark::kMarker, style.marker});
  }
  return legend;
}

// Start circles, end squares and the marks, at pixel positions given by `to_pixel`.
template <class ToPixel>
void DrawPlaceMarks(cv::Mat& image, const std::vector<PlotPath>& paths,
                    const std::vector<PlacedMark>& marks, ToPixel&& to_pixel) {
  for (const PlotPath& path : paths) {
    if (path.points_m.empty()) continue;
    const cv::Scalar colour = Bgr(path.colour);
    DrawMarker(image, to_pixel(path.points_m.front()), Marker::kCircle, colour, 7, 2);
    DrawMarker(image, to_pixel(path.points_m.back()), Marker::kSquare, colour, 6, 2);
  }
  for (const PlacedMark& mark : marks) {
    const KindStyle style = StyleOfKind(mark.kind);
    const bool lost = mark.kind == "lost";
    const bool small = mark.kind == "contact";
    DrawMarker(image, to_pixel(mark.position_m), style.marker, style.colour,
               lost ? 11 : small ? 4 : 7, lost ? 3 : 2);
  }
}

std::vector<LegendEntry> PathLegend(const std::vector<PlotPath>& paths,
                                    const std::vector<PlacedMark>& marks) {
  std::vector<LegendEntry> legend;
  for (const PlotPath& path : paths) {
    legend.push_back({path.label, Bgr(path.colour), LegendEntry::Mark::kLine, Marker::kCircle,
                      std::min(path.thickness_px, 6)});
  }
  if (!paths.empty()) {
    legend.push_back({"start", kAxis, LegendEntry::Mark::kMarker, Marker::kCircle});
    legend.push_back({"end", kAxis, LegendEntry::Mark::kMarker, Marker::kSquare});
  }
  std::set<std::string> kinds;
  for (const PlacedMark& m : marks) kinds.insert(m.kind);
  for (LegendEntry& e : MarkLegend(kinds)) legend.push_back(std::move(e));
  return legend;
}

}  // namespace

std::vector<std::uint8_t> DrawTrajectoriesPng(const std::vector<PlotPath>& paths,
                                              const std::vector<PlacedMark>& marks,
                                              const std::string& title, PlotSize size) {
  const std::vector<LegendEntry> legend = PathLegend(paths, marks);
  const int legend_h = LegendStripHeight(legend, size.width_px - 80);
  cv::Mat image(size.height_px, size.width_px, CV_8UC3, kWhite);
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const PlotPath& path : paths) {
    for (const Point2& p : path.points_m) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  }
  if (!std::isfinite(x0)) x0 = -1.0, x1 = 1.0, y0 = -1.0, y1 = 1.0;
  const cv::Rect area(60, 34, size.width_px - 60 - 16, size.height_px - 34 - 44 - legend_h);
  // Equal scale on both axes, the data centred, 5 % margin and at least 1 m of extent.
  const double pad = 0.05 * std::max({x1 - x0, y1 - y0, 1.0});
  x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
  const double metres_per_px = std::max((x1 - x0) / area.width, (y1 - y0) / area.height);
  const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  const Axes axes{area, cx - 0.5 * metres_per_px * area.width,
                  cx + 0.5 * metres_per_px * area.width, cy - 0.5 * metres_per_px * area.height,
                  cy + 0.5 * metres_per_px * area.height};
  DrawGrid(image, axes, "x [m]", "y [m]");
  for (const PlotPath& path : paths) {
    std::vector<cv::Point> points;
    points.reserve(path.points_m.size());
    for (const Point2& p : path.points_m) points.push_back(axes.Fixed(p.x, p.y));
    if (!points.empty()) {
      cv::polylines(image, points, false, Bgr(path.colour), path.thickness_px, cv::LINE_AA, 4);
    }
  }
  DrawPlaceMarks(image, paths, marks, [&](const Point2& p) {
    const cv::Point2d q = axes.ToPixel(p.x, p.y);
    return cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
  });
  DrawLegendStrip(image, legend, {60, size.height_px - legend_h - 4, size.width_px - 80, legend_h});
  Title(image, title);
  return EncodePng(image);
}

std::vector<std::uint8_t> DrawTimePanelsPng(const std::vector<TimePanel>& panels,
                                            const TimeMarks& marks, const std::string& title,
                                            PlotSize size) {
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  std::set<std::string> labels_seen;
  std::vector<LegendEntry> legend;
  for (const TimePanel& panel : panels) {
    for (const TimeSeries& s : panel.series) {
      for (double t : s.t_s) t0 = std::min(t0, t - marks.origin_s), t1 = std::max(t1, t - marks.origin_s);
      if (labels_seen.insert(s.label).second) {
        legend.push_back({s.label, Bgr(s.colour), LegendEntry::Mark::kLine, Marker::kCircle,
                          std::min(s.thickness_px, 4)});
      }
    }
  }
  if (!std::isfinite(t0)) t0 = 0.0, t1 = 1.0;
  if (t1 <= t0) t1 = t0 + 1.0;
  std::map<std::string, std::size_t> kind_counts;
  for (const EventMark& e : marks.events) ++kind_counts[e.kind];
  for (const auto& [kind, count] : kind_counts) {
    const KindStyle style = StyleOfKind(kind);
    legend.push_back({count > kManyEvents ? kind + " (ticks)" : kind, style.colour,
                      LegendEntry::Mark::kDashed});
  }
  if (!marks.collapses_s.empty()) {
    legend.push_back({"collapse of the scan match", cv::Scalar(200, 215, 255),
                      LegendEntry::Mark::kSwatch});
  }
  if (marks.lost_at_s) legend.push_back({"lost track", kLost, LegendEntry::Mark::kLine});

  const int left = 80, right = 16, top = 34, gap = 14, bottom = 46;
  const int legend_h = LegendStripHeight(legend, size.width_px - left - right);
  cv::Mat image(size.height_px, size.width_px, CV_8UC3, kWhite);
  DrawLegendStrip(image, legend, {left, top, size.width_px - left - right, legend_h});
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int first_top = top + legend_h + 6;
  const int panel_h = (size.height_px - first_top - bottom - gap * (n - 1)) / n;
  const int panel_w = size.width_px - left - right;
  for (int p = 0; p < static_cast<int>(panels.size()); ++p) {
    const TimePanel& panel = panels[static_cast<std::size_t>(p)];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const TimeSeries& s : panel.series) {
      for (double v : s.values) {
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
      }
    }
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    Axes axes{cv::Rect(left, first_top + p * (panel_h + gap), panel_w, panel_h), t0, t1, 0.0, 1.0,
              panel.log_y};
    if (panel.log_y) {
      axes.y0 = 1.0;
      axes.y1 = std::pow(10.0, std::ceil(std::log10(std::max(hi, 10.0)) - 1e-9));
    } else {
      axes.y0 = std::min(0.0, lo);
      axes.y1 = std::max(0.0, hi);
      const double span = axes.y1 - axes.y0;
      if (span <= 0.0) axes.y1 = axes.y0 + 1.0;
      if (axes.y1 > 0.0) axes.y1 += 0.08 * (axes.y1 - axes.y0);
      if (axes.y0 < 0.0) axes.y0 -= 0.08 * (axes.y1 - axes.y0);
    }
    const int top_v = axes.area.y + 1, bottom_v = axes.area.y + axes.area.height - 1;
    for (const auto& [start, end] : marks.collapses_s) {
      const int u0 = static_cast<int>(std::lround(axes.ToPixel(start - marks.origin_s, axes.y0).x));
      const int u1 = static_cast<int>(std::lround(axes.ToPixel(end - marks.origin_s, axes.y0).x));
      cv::rectangle(image, cv::Rect(u0, top_v, std::max(2, u1 - u0 + 1), bottom_v - top_v),
                    cv::Scalar(200, 215, 255), cv::FILLED);
    }
    const bool last = p + 1 == static_cast<int>(panels.size());
    DrawGrid(image, axes, "time [s]", panel.y_title, last);
    for (const EventMark& e : marks.events) {
      const KindStyle style = StyleOfKind(e.kind);
      const int u = static_cast<int>(std::lround(axes.ToPixel(e.time_s - marks.origin_s, axes.y0).x));
      if (u < axes.area.x || u > axes.area.x + axes.area.width) continue;
      if (kind_counts[e.kind] > kManyEvents) {
        cv::line(image, {u, top_v}, {u, top_v + 7}, style.colour, 1);
      } else {
        DrawDashedVertical(image, u, top_v, bottom_v, style.colour);
      }
    }
    if (!panel.log_y && axes.y0 < 0.0) {
      const int zero_v = static_cast<int>(std::lround(axes.ToPixel(t0, 0.0).y));
      cv::line(image, {axes.area.x, zero_v}, {axes.area.x + axes.area.width, zero_v}, kAxis, 1);
    }
    for (const TimeSeries& s : panel.series) {
      std::vector<cv::Point> points;
      for (std::size_t i = 0; i < s.t_s.size() && i < s.values.size(); ++i) {
        points.push_back(axes.Fixed(s.t_s[i] - marks.origin_s, s.values[i]));
      }
      if (!points.empty()) {
        cv::polylines(image, points, false, Bgr(s.colour), s.thickness_px, cv::LINE_AA, 4);
      }
    }
    if (marks.lost_at_s) {
      const int u = static_cast<int>(std::lround(axes.ToPixel(*marks.lost_at_s - marks.origin_s, axes.y0).x));
      cv::line(image, {u, top_v}, {u, bottom_v}, kLost, 2);
    }
  }
  Title(image, title);
  return EncodePng(image);
}

std::vector<std::uint8_t> DrawLogLogPng(const std::vector<XySeries>& series,
                                        const std::string& x_title, const std::string& y_title,
                                        const std::string& title, PlotSize size) {
  // What a log axis can show.
  auto drawable = [](double x, double y) {
    return x > 0.0 && y > 0.0 && std::isfinite(x) && std::isfinite(y);
  };
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  std::vector<LegendEntry> legend;
  for (const XySeries& s : series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!drawable(s.x[i], s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
    legend.push_back({s.label, Bgr(s.colour),
                      s.dashed ? LegendEntry::Mark::kDashed : LegendEntry::Mark::kMarker,
                      Marker::kCircle});
  }
  if (!std::isfinite(x0)) x0 = 1.0, x1 = 10.0, y0 = 1.0, y1 = 10.0;
  // Whole decades on y, a margin of a fifth of a decade on x.
  y0 = std::pow(10.0, std::floor(std::log10(y0) + 1e-9));
  y1 = std::pow(10.0, std::ceil(std::log10(y1) - 1e-9));
  if (y1 <= y0) y1 = 10.0 * y0;
  x0 /= std::pow(10.0, 0.2);
  x1 *= std::pow(10.0, 0.2);

  const int left = 80, right = 16, top = 34, bottom = 46;
  const int legend_h = LegendStripHeight(legend, size.width_px - left - right);
  cv::Mat image(size.height_px, size.width_px, CV_8UC3, kWhite);
  DrawLegendStrip(image, legend, {left, top, size.width_px - left - right, legend_h});
  const int plot_top = top + legend_h + 6;
  Axes axes{cv::Rect(left, plot_top, size.width_px - left - right,
                     size.height_px - plot_top - bottom),
            x0, x1, y0, y1, true, true};
  DrawGrid(image, axes, x_title, y_title, true);
  for (const XySeries& s : series) {
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (drawable(s.x[i], s.y[i])) points.push_back(axes.Fixed(s.x[i], s.y[i]));
    }
    if (points.size() >= 2 && s.dashed) {
      // Dashes of about 8 pixels along each segment (points are in 1/16 pixels).
      for (std::size_t i = 1; i < points.size(); ++i) {
        const cv::Point2d a = points[i - 1], b = points[i];
        const double length = cv::norm(b - a) / 16.0;
        const int dashes = std::max(1, static_cast<int>(length / 8.0));
        for (int d = 0; d < dashes; d += 2) {
          const cv::Point2d from = a + (b - a) * (static_cast<double>(d) / dashes);
          const cv::Point2d to = a + (b - a) * (static_cast<double>(d + 1) / dashes);
          cv::line(image, cv::Point(from), cv::Point(to), Bgr(s.colour), 1, cv::LINE_AA, 4);
        }
      }
    } else if (points.size() >= 2) {
      cv::polylines(image, points, false, Bgr(s.colour), 2, cv::LINE_AA, 4);
    }
    if (!s.dashed) {
      for (const cv::Point& p : points) {
        DrawMarker(image, {p.x / 16, p.y / 16}, Marker::kCircle, Bgr(s.colour), 4, 2);
      }
    }
  }
  Title(image, title);
  return EncodePng(image);
}

std::vector<std::uint8_t> DrawMapOverTruthPng(const OccupancyImage& estimate,
                                              const OccupancyImage& truth,
                                              const Pose2& truth_T_estimate,
                                              const std::vector<PlotPath>& paths,
                                              const std::vector<PlacedMark>& marks,
                                              int max_side_px) {
  if (truth.width <= 0 || truth.height <= 0 || estimate.width <= 0 || estimate.height <= 0) {
    throw std::invalid_argument("DrawMapOverTruthPng: empty map");
  }
  // The canvas covers the corners of both rasters in the truth frame.
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto cover = [&](const OccupancyImage& image, const Pose2& frame_T_map) {
    const Pose2 frame_T_image = frame_T_map * Pose2{image.origin_x_m, image.origin_y_m,
                                                    image.origin_yaw_rad};
    const double w = image.width * image.resolution_m, h = image.height * image.resolution_m;
    for (const Point2 corner : {Point2{0.0, 0.0}, Point2{w, 0.0}, Point2{0.0, h}, Point2{w, h}}) {
      const Point2 p = frame_T_image * corner;
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
  };
  cover(truth, Pose2{});
  // The estimate's walls and the paths, not its free cells: dropped readings trace free space to
  // max range in every direction and would shrink the map to a corner of the picture.
  auto include = [&](const Point2& p) {
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  };
  for (int row = 0; row < estimate.height; ++row) {
    for (int col = 0; col < estimate.width; ++col) {
      if (dpeval::IsOccupied(estimate, col, row)) {
        include(truth_T_estimate * dpeval::CellCenter(estimate, col, row));
      }
    }
  }
  for (const PlotPath& path : paths) {
    for (const Point2& p : path.points_m) include(p);
  }
  const double margin_m = 0.03 * std::max(x1 - x0, y1 - y0);
  x0 -= margin_m, x1 += margin_m, y0 -= margin_m, y1 += margin_m;
  const double pixel_m = std::max(x1 - x0, y1 - y0) / std::max(100, max_side_px);
  const int width = std::max(1, static_cast<int>(std::ceil((x1 - x0) / pixel_m)));
  const int height = std::max(1, static_cast<int>(std::ceil((y1 - y0) / pixel_m)));

  const cv::Scalar free_colour(236, 236, 236), true_colour(220, 140, 40), est_colour(40, 40, 220),
      both_colour(30, 30, 30);
  std::vector<LegendEntry> legend = {
      {"true wall", true_colour, LegendEntry::Mark::kSwatch},
      {"estimated wall", est_colour, LegendEntry::Mark::kSwatch},
      {"both", both_colour, LegendEntry::Mark::kSwatch},
      {"seen free (estimate)", free_colour, LegendEntry::Mark::kSwatch}};
  for (LegendEntry& e : PathLegend(paths, marks)) legend.push_back(std::move(e));
  // Title strip above, then the map, then the scale bar and the legend strip.
  const int title_h = 32, scale_h = 30;
  const int legend_h = LegendStripHeight(legend, std::max(width, 500) - 16);
  const int image_w = std::max(width, 500);
  cv::Mat image(title_h + height + scale_h + legend_h, image_w, CV_8UC3, kWhite);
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
  auto vec = [](const cv::Scalar& c) {
    return cv::Vec3b(static_cast<std::uint8_t>(c[0]), static_cast<std::uint8_t>(c[1]),
                     static_cast<std::uint8_t>(c[2]));
  };
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const std::uint8_t l = layer[static_cast<std::size_t>(v) * width + u];
      cv::Vec3b& px = canvas.at<cv::Vec3b>(v, u);
      if ((l & kTrueWall) && (l & kEstWall)) {
        px = vec(both_colour);
      } else if (l & kEstWall) {
        px = vec(est_colour);
      } else if (l & kTrueWall) {
        px = vec(true_colour);
      } else if (l & kKnown) {
        px = vec(free_colour);
      }
    }
  }
  auto fixed = [&](const Point2& p) {
    return cv::Point(static_cast<int>(std::lround((p.x - x0) / pixel_m * 16.0)),
                     static_cast<int>(std::lround((y1 - p.y) / pixel_m * 16.0)));
  };
  for (const PlotPath& path : paths) {
    std::vector<cv::Point> points;
    for (const Point2& p : path.points_m) points.push_back(fixed(p));
    if (!points.empty()) {
      cv::polylines(canvas, points, false, Bgr(path.colour), path.thickness_px, cv::LINE_AA, 4);
    }
  }
  DrawPlaceMarks(canvas, paths, marks, [&](const Point2& p) {
    return cv::Point(static_cast<int>(std::lround((p.x - x0) / pixel_m)),
                     static_cast<int>(std::lround((y1 - p.y) / pixel_m)));
  });
  // A scale bar of a round length near a fifth of the width, below the map.
  const double bar_m = NiceStep((x1 - x0) / 5.0, 1);
  const int bar_px = static_cast<int>(std::lround(bar_m / pixel_m));
  const cv::Point bar_start(12, title_h + height + 16);
  cv::line(image, bar_start, {bar_start.x + bar_px, bar_start.y}, kBlack, 3);
  cv::line(image, {bar_start.x, bar_start.y - 5}, {bar_start.x, bar_start.y + 5}, kBlack, 2);
  cv::line(image, {bar_start.x + bar_px, bar_start.y - 5}, {bar_start.x + bar_px, bar_start.y + 5},
           kBlack, 2);
  Text(image, TickLabel(bar_m, bar_m) + " m", {bar_start.x + bar_px + 8, bar_start.y + 5});
  DrawLegendStrip(image, legend, {8, title_h + height + scale_h, image_w - 16, legend_h});
  Title(image, "Estimated map over ground truth (aligned)");
  return EncodePng(image);
}

void WritePngFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& png) {
  WriteFileAtomically(path,
                      std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
                      true);
}

}  // namespace dpslam::report
