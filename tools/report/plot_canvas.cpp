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

void DrawYLines(cv::Mat& image, const Axes& axes, const std::string& y_title) {
  const double y_step = NiceStep(axes.y1 - axes.y0, 6);
  for (double y = std::ceil(axes.y0 / y_step) * y_step; y <= axes.y1 + 1e-9 * y_step; y += y_step) {
    const int v = static_cast<int>(std::lround(axes.ToPixel(axes.x0, y).y));
    cv::line(image, {axes.area.x, v}, {axes.area.x + axes.area.width, v}, kGrid, 1);
    const std::string label = TickLabel(y, y_step);
    const cv::Size s = TextSize(label);
    Text(image, label, {axes.area.x - s.width - 6, v + s.height / 2});
  }
  cv::rectangle(image, axes.area, kAxis, 1);
  Text(image, y_title, {axes.area.x - 50 < 2 ? 2 : axes.area.x - 50, axes.area.y - 8});
}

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

void DrawGrid(cv::Mat& image, const Axes& axes, const std::string& x_title,
              const std::string& y_title) {
  const double x_step = NiceStep(axes.x1 - axes.x0, 8);
  for (double x = std::ceil(axes.x0 / x_step) * x_step; x <= axes.x1 + 1e-9 * x_step; x += x_step) {
    const int u = static_cast<int>(std::lround(axes.ToPixel(x, axes.y0).x));
    cv::line(image, {u, axes.area.y}, {u, axes.area.y + axes.area.height}, kGrid, 1);
    const std::string label = TickLabel(x, x_step);
    const cv::Size s = TextSize(label);
    Text(image, label, {u - s.width / 2, axes.area.y + axes.area.height + s.height + 6});
  }
  DrawYLines(image, axes, y_title);
  const cv::Size xs = TextSize(x_title);
  Text(image, x_title,
       {axes.area.x + axes.area.width - xs.width,
        axes.area.y + axes.area.height + 2 * xs.height + 14});
}

void DrawYGrid(cv::Mat& image, const Axes& axes, const std::string& y_title) {
  DrawYLines(image, axes, y_title);
}

void Title(cv::Mat& image, const std::string& title) {
  const cv::Size s = TextSize(title, 0.6, 1);
  Text(image, title, {(image.cols - s.width) / 2, 24}, 0.6, kBlack, 1);
}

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
    const LegendEntry& e = entries[i];
    const int y = box.y + 4 + row_h * static_cast<int>(i) + row_h / 2;
    if (e.mark == LegendEntry::Mark::kSwatch) {
      cv::rectangle(image, cv::Rect(box.x + 12, y - 5, 14, 10), e.colour, cv::FILLED);
      cv::rectangle(image, cv::Rect(box.x + 12, y - 5, 14, 10), kAxis, 1);
    } else if (e.mark == LegendEntry::Mark::kCircle) {
      cv::circle(image, {box.x + 19, y}, 5, e.colour, 2, cv::LINE_AA);
    } else if (e.mark == LegendEntry::Mark::kDashed) {
      for (int x = box.x + 6; x < box.x + 32; x += 8) {
        cv::line(image, {x, y}, {std::min(x + 4, box.x + 32), y}, e.colour, 2, cv::LINE_AA);
      }
    } else {
      cv::line(image, {box.x + 6, y}, {box.x + 32, y}, e.colour, 2, cv::LINE_AA);
    }
    Text(image, e.label, {box.x + 40, y + 5});
  }
}

}  // namespace dpslam::report
