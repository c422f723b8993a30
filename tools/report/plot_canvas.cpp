#include "report/plot_canvas.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace dpslam::report {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kRowHeight = 20;

int EntryWidth(const LegendEntry& e) { return 40 + TextSize(e.label).width + 16; }

}  // namespace

cv::Scalar Bgr(const Rgb& c) { return cv::Scalar(c.b, c.g, c.r); }

void Text(cv::Mat& image, const std::string& text, cv::Point origin, double scale,
          const cv::Scalar& colour, int thickness) {
  cv::putText(image, text, origin, kFont, scale, colour, thickness, cv::LINE_AA);
}

cv::Size TextSize(const std::string& text, double scale, int thickness) {
  int baseline = 0;
  return cv::getTextSize(text, kFont, scale, thickness, &baseline);
}

void Title(cv::Mat& image, const std::string& title) {
  const cv::Size s = TextSize(title, 0.6, 1);
  Text(image, title, {(image.cols - s.width) / 2, 22}, 0.6, kBlack, 1);
}

double NiceStep(double range, int target) {
  if (!(range > 0.0)) return 1.0;
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double nice = norm < 1.5 ? 1.0 : norm < 3.5 ? 2.0 : norm < 7.5 ? 5.0 : 10.0;
  return nice * magnitude;
}

std::string TickLabel(double value, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0"
  return fmt::format("{:.{}f}", value, decimals);
}

std::vector<std::uint8_t> EncodePng(const cv::Mat& image) {
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", image, png)) throw std::runtime_error("PNG encoding failed");
  return png;
}

cv::Point2d Axes::ToPixel(double x, double y) const {
  double fy = 0.0;
  if (log_y) {
    const double ly = std::log10(std::max(y, y0));
    fy = (ly - std::log10(y0)) / (std::log10(y1) - std::log10(y0));
  } else {
    fy = (y - y0) / (y1 - y0);
  }
  const double fx = log_x ? (std::log10(std::max(x, x0)) - std::log10(x0)) /
                                (std::log10(x1) - std::log10(x0))
                          : (x - x0) / (x1 - x0);
  return {area.x + fx * area.width, area.y + area.height - fy * area.height};
}

cv::Point Axes::Fixed(double x, double y) const {
  const cv::Point2d p = ToPixel(x, y);
  return {static_cast<int>(std::lround(p.x * 16.0)), static_cast<int>(std::lround(p.y * 16.0))};
}

void DrawGrid(cv::Mat& image, const Axes& axes, const std::string& x_title,
              const std::string& y_title, bool x_labels) {
  auto x_tick = [&](double x, const std::string& label) {
    const int u = static_cast<int>(std::lround(axes.ToPixel(x, axes.y0).x));
    cv::line(image, {u, axes.area.y}, {u, axes.area.y + axes.area.height}, kGrid, 1);
    if (!x_labels) return;
    const cv::Size s = TextSize(label);
    Text(image, label, {u - s.width / 2, axes.area.y + axes.area.height + s.height + 6});
  };
  if (axes.log_x) {
    // 1, 2 and 5 times each power of ten.
    for (double decade = std::pow(10.0, std::floor(std::log10(axes.x0)));
         decade <= axes.x1 * 1.0001; decade *= 10.0) {
      for (const double m : {1.0, 2.0, 5.0}) {
        const double x = m * decade;
        if (x >= axes.x0 * 0.9999 && x <= axes.x1 * 1.0001) x_tick(x, fmt::format("{:g}", x));
      }
    }
  } else {
    const double x_step = NiceStep(axes.x1 - axes.x0, std::max(2, axes.area.width / 90));
    for (double x = std::ceil(axes.x0 / x_step) * x_step; x <= axes.x1 + 1e-9 * x_step;
         x += x_step) {
      x_tick(x, TickLabel(x, x_step));
    }
  }
  DrawYGrid(image, axes, y_title);
  if (x_labels && !x_title.empty()) {
    const cv::Size xs = TextSize(x_title);
    Text(image, x_title,
         {axes.area.x + axes.area.width - xs.width,
          axes.area.y + axes.area.height + 2 * xs.height + 14});
  }
}

void DrawYGrid(cv::Mat& image, const Axes& axes, const std::string& y_title) {
  auto y_tick = [&](double y, const std::string& label) {
    const int v = static_cast<int>(std::lround(axes.ToPixel(axes.x0, y).y));
    cv::line(image, {axes.area.x, v}, {axes.area.x + axes.area.width, v}, kGrid, 1);
    const cv::Size s = TextSize(label);
    Text(image, label, {axes.area.x - s.width - 6, v + s.height / 2});
  };
  if (axes.log_y) {
    for (double y = std::pow(10.0, std::ceil(std::log10(axes.y0) - 1e-9)); y <= axes.y1 * 1.0001;
         y *= 10.0) {
      y_tick(y, y >= 1.0 ? fmt::format("{:.0f}", y) : fmt::format("{:g}", y));
    }
  } else {
    const double y_step = NiceStep(axes.y1 - axes.y0, std::max(2, axes.area.height / 40));
    for (double y = std::ceil(axes.y0 / y_step) * y_step; y <= axes.y1 + 1e-9 * y_step;
         y += y_step) {
      y_tick(y, TickLabel(y, y_step));
    }
  }
  cv::rectangle(image, axes.area, kAxis, 1);
  if (!y_title.empty()) Text(image, y_title, {axes.area.x + 6, axes.area.y + 16}, 0.45, kAxis);
}

KindStyle StyleOfKind(const std::string& kind) {
  if (kind == "lost") return {kLost, Marker::kCross};
  if (kind == "bump") return {Bgr({148, 103, 189}), Marker::kTriangle};
  if (kind == "wheel_slip") return {Bgr({255, 127, 14}), Marker::kDiamond};
  if (kind == "encoder_spike") return {Bgr({140, 86, 75}), Marker::kPlus};
  if (kind == "corrupted_scan") return {Bgr({227, 119, 194}), Marker::kSquare};
  if (kind == "person") return {Bgr({188, 189, 34}), Marker::kCircle};
  if (kind == "contact") return {Bgr({23, 190, 207}), Marker::kStar};
  return {Bgr({127, 127, 127}), Marker::kCircle};
}

void DrawMarker(cv::Mat& image, cv::Point c, Marker marker, const cv::Scalar& colour,
                int r, int thickness) {
  switch (marker) {
    case Marker::kCircle:
      cv::circle(image, c, r, colour, thickness, cv::LINE_AA);
      break;
    case Marker::kSquare:
      cv::rectangle(image, {c.x - r, c.y - r}, {c.x + r, c.y + r}, colour, thickness, cv::LINE_AA);
      break;
    case Marker::kTriangle: {
      const std::vector<cv::Point> p = {{c.x, c.y - r}, {c.x + r, c.y + r}, {c.x - r, c.y + r}};
      cv::polylines(image, p, true, colour, thickness, cv::LINE_AA);
      break;
    }
    case Marker::kDiamond: {
      const std::vector<cv::Point> p = {{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r},
                                        {c.x - r, c.y}};
      cv::polylines(image, p, true, colour, thickness, cv::LINE_AA);
      break;
    }
    case Marker::kPlus:
      cv::line(image, {c.x - r, c.y}, {c.x + r, c.y}, colour, thickness, cv::LINE_AA);
      cv::line(image, {c.x, c.y - r}, {c.x, c.y + r}, colour, thickness, cv::LINE_AA);
      break;
    case Marker::kCross:
      cv::line(image, {c.x - r, c.y - r}, {c.x + r, c.y + r}, colour, thickness, cv::LINE_AA);
      cv::line(image, {c.x - r, c.y + r}, {c.x + r, c.y - r}, colour, thickness, cv::LINE_AA);
      break;
    case Marker::kStar:
      DrawMarker(image, c, Marker::kPlus, colour, r, thickness);
      DrawMarker(image, c, Marker::kCross, colour, r * 3 / 4, std::max(1, thickness - 1));
      break;
  }
}

namespace {

// The mark of a legend entry centred at (x + 17, y), 28 pixels wide.
void DrawLegendMark(cv::Mat& image, const LegendEntry& e, int x, int y) {
  switch (e.mark) {
    case LegendEntry::Mark::kSwatch:
      cv::rectangle(image, cv::Rect(x + 8, y - 5, 18, 10), e.colour, cv::FILLED);
      cv::rectangle(image, cv::Rect(x + 8, y - 5, 18, 10), kAxis, 1);
      break;
    case LegendEntry::Mark::kCircle:
      cv::circle(image, {x + 17, y}, 5, e.colour, 2, cv::LINE_AA);
      break;
    case LegendEntry::Mark::kMarker:
      DrawMarker(image, {x + 17, y}, e.marker, e.colour, 5, 2);
      break;
    case LegendEntry::Mark::kDashed:
      for (int d = x + 4; d < x + 32; d += 8) {
        cv::line(image, {d, y}, {std::min(d + 4, x + 32), y}, e.colour, e.thickness_px,
                 cv::LINE_AA);
      }
      break;
    case LegendEntry::Mark::kLine:
      cv::line(image, {x + 4, y}, {x + 32, y}, e.colour, e.thickness_px, cv::LINE_AA);
      break;
  }
}

}  // namespace

void DrawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_right) {
  if (entries.empty()) return;
  int text_width = 0;
  for (const LegendEntry& e : entries) text_width = std::max(text_width, TextSize(e.label).width);
  const int row_h = 18;
  const cv::Rect box(top_right.x - text_width - 46, top_right.y, text_width + 46,
                     row_h * static_cast<int>(entries.size()) + 8);
  cv::rectangle(image, box, kWhite, cv::FILLED);
  cv::rectangle(image, box, kAxis, 1);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int y = box.y + 4 + row_h * static_cast<int>(i) + row_h / 2;
    DrawLegendMark(image, entries[i], box.x + 2, y);
    Text(image, entries[i].label, {box.x + 40, y + 5});
  }
}

int LegendStripHeight(const std::vector<LegendEntry>& entries, int width) {
  if (entries.empty()) return 0;
  int rows = 1, x = 0;
  for (const LegendEntry& e : entries) {
    const int w = EntryWidth(e);
    if (x > 0 && x + w > width) ++rows, x = 0;
    x += w;
  }
  return rows * kRowHeight + 6;
}

int DrawLegendStrip(cv::Mat& image, const std::vector<LegendEntry>& entries,
                    const cv::Rect& area) {
  int x = area.x, y = area.y + kRowHeight / 2 + 3;
  for (const LegendEntry& e : entries) {
    const int w = EntryWidth(e);
    if (x > area.x && x + w > area.x + area.width) x = area.x, y += kRowHeight;
    DrawLegendMark(image, e, x, y);
    Text(image, e.label, {x + 40, y + 5});
    x += w;
  }
  return LegendStripHeight(entries, area.width);
}

}  // namespace dpslam::report
