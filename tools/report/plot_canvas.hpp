#pragma once
// Drawing helpers shared by the report's plots (plots.cpp, sweep_plots.cpp): text, axes with
// round grid steps, titles, legends and PNG encoding. OpenCV types appear here, so this header
// is for the report library's own .cpp files only, never for a public header.

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "report/plots.hpp"

namespace dpslam::report {

inline const cv::Scalar kBlack(0, 0, 0);
inline const cv::Scalar kGrid(225, 225, 225);
inline const cv::Scalar kAxis(90, 90, 90);
inline const cv::Scalar kWhite(255, 255, 255);
inline constexpr double kFontScale = 0.45;

cv::Scalar Bgr(const Rgb& c);

// Anti-aliased Hershey text with its baseline at `origin`.
void Text(cv::Mat& image, const std::string& text, cv::Point origin, double scale = kFontScale,
          const cv::Scalar& colour = kBlack, int thickness = 1);
cv::Size TextSize(const std::string& text, double scale = kFontScale, int thickness = 1);

// Grid spacing of 1, 2 or 5 times a power of ten giving about `target` intervals over `range`.
double NiceStep(double range, int target);
// `value` with as many decimals as `step` needs (no "-0").
std::string TickLabel(double value, double step);

// Throws std::runtime_error when OpenCV cannot encode the image.
std::vector<std::uint8_t> EncodePng(const cv::Mat& image);

// A linear map from data coordinates to the pixels of a plot area.
struct Axes {
  cv::Rect area;
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;
  cv::Point2d ToPixel(double x, double y) const {
    return {area.x + (x - x0) / (x1 - x0) * area.width,
            area.y + area.height - (y - y0) / (y1 - y0) * area.height};
  }
  // The pixel as cv::Point in 1/16 pixel units (shift = 4) for smooth anti-aliased lines.
  cv::Point Fixed(double x, double y) const {
    const cv::Point2d p = ToPixel(x, y);
    return {static_cast<int>(std::lround(p.x * 16.0)), static_cast<int>(std::lround(p.y * 16.0))};
  }
};

// Grid lines and tick labels on both axes, the frame, and axis titles.
void DrawGrid(cv::Mat& image, const Axes& axes, const std::string& x_title,
              const std::string& y_title);
// Horizontal grid lines and their labels only (for plots whose x axis is categories), the
// frame and the y title.
void DrawYGrid(cv::Mat& image, const Axes& axes, const std::string& y_title);

// A title centred at the top of the image.
void Title(cv::Mat& image, const std::string& title);

struct LegendEntry {
  enum class Mark { kLine, kDashed, kSwatch, kCircle };
  std::string label;
  cv::Scalar colour;
  Mark mark = Mark::kLine;
};

// A legend box with its top-right corner at `top_right`.
void DrawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_right);

}  // namespace dpslam::report
