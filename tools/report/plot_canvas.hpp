#pragma once
// Drawing helpers shared by the report's pictures (plots.cpp, map_image.cpp, animation.cpp,
// sweep_report.cpp): text, axes with round grid steps, titles, markers, legends and PNG
// encoding. OpenCV types appear here, so this header is for the report library's own .cpp
// files only, never for a public header.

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
inline const cv::Scalar kLost(0, 0, 230);  // BGR red: the lost-track mark everywhere
inline constexpr double kFontScale = 0.45;

cv::Scalar Bgr(const Rgb& c);

void Text(cv::Mat& image, const std::string& text, cv::Point origin, double scale = kFontScale,
          const cv::Scalar& colour = kBlack, int thickness = 1);
cv::Size TextSize(const std::string& text, double scale = kFontScale, int thickness = 1);
// The title centred in the top 30 pixels.
void Title(cv::Mat& image, const std::string& title);

// Grid spacing of 1, 2 or 5 times a power of ten giving about `target` intervals over `range`.
double NiceStep(double range, int target);
// `value` with as many decimals as `step` needs.
std::string TickLabel(double value, double step);

std::vector<std::uint8_t> EncodePng(const cv::Mat& image);

// A linear (or, with log_y / log_x, base-10 logarithmic in y / x) map from data to the pixels
// of an area.
struct Axes {
  cv::Rect area;
  double x0 = 0.0, x1 = 1.0, y0 = 0.0, y1 = 1.0;  // on a log axis the values, > 0
  bool log_y = false;
  bool log_x = false;
  cv::Point2d ToPixel(double x, double y) const;
  // The pixel as cv::Point in 1/16 pixel units (shift = 4) for smooth anti-aliased lines.
  cv::Point Fixed(double x, double y) const;
};

// Grid lines, tick labels (x labels only when `x_labels`), the frame and axis titles.
void DrawGrid(cv::Mat& image, const Axes& axes, const std::string& x_title,
              const std::string& y_title, bool x_labels = true);
// Horizontal grid lines and their labels only (for plots whose x axis is categories), the
// frame and the y title.
void DrawYGrid(cv::Mat& image, const Axes& axes, const std::string& y_title);

// Marker shapes: rare events have one each, so that they read without colour too.
enum class Marker { kCircle, kTriangle, kDiamond, kSquare, kPlus, kCross, kStar };
struct KindStyle {
  cv::Scalar colour;
  Marker marker;
};
// The style of an events.csv kind (wheel_slip, bump, encoder_spike, corrupted_scan, person,
// contact; anything else grey) or of "lost" (the lost-track mark), the same in every picture.
KindStyle StyleOfKind(const std::string& kind);
void DrawMarker(cv::Mat& image, cv::Point centre, Marker marker, const cv::Scalar& colour,
                int radius_px = 6, int thickness = 2);

struct LegendEntry {
  enum class Mark { kLine, kDashed, kSwatch, kCircle, kMarker };
  std::string label;
  cv::Scalar colour;
  Mark mark = Mark::kLine;
  Marker marker = Marker::kCircle;  // for kMarker
  int thickness_px = 2;
};
// A legend box with its top-right corner at `top_right` (drawn over the plot).
void DrawLegend(cv::Mat& image, const std::vector<LegendEntry>& entries, cv::Point top_right);
// Legend entries laid out left to right in rows inside `area` (outside every plot area);
// returns the height used.
int DrawLegendStrip(cv::Mat& image, const std::vector<LegendEntry>& entries, const cv::Rect& area);
// The height DrawLegendStrip needs for `entries` in `width` pixels.
int LegendStripHeight(const std::vector<LegendEntry>& entries, int width);

}  // namespace dpslam::report
