#pragma once
// Plots for reports (DESIGN.md section 2, `dpslam run`; issue 15): trajectories, quantities
// over time in stacked panels (errors, the filter's statistics) with the rare events, the
// collapses and the loss marked, and the estimated map over the ground truth. Drawn with OpenCV
// and returned as PNG bytes; OpenCV headers stay out of this header. Legends sit outside the
// plot areas.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"

namespace dpslam::report {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

// The colours the report uses for the three trajectories, so that every picture agrees. The
// truth is drawn wide and light under the others so that it shows where they cover it.
inline constexpr Rgb kTruthColour{150, 150, 150};
inline constexpr Rgb kEstimateColour{214, 39, 40};
inline constexpr Rgb kOdometryColour{31, 119, 180};
inline constexpr int kTruthThickness = 6;

// One named path in world metres.
struct PlotPath {
  std::string label;
  std::vector<Point2> points_m;
  Rgb colour;
  int thickness_px = 2;
};

struct PlotSize {
  int width_px = 900;
  int height_px = 700;
};

// A rare event to mark on time plots (from the simulator's events.csv).
struct EventMark {
  double time_s = 0.0;
  std::string kind;  // wheel_slip, bump, encoder_spike, corrupted_scan, person, contact, ...
};

// A mark at a place (world metres): an event where the truth was at its time, or kind "lost"
// where the run lost track.
struct PlacedMark {
  Point2 position_m;
  std::string kind;
};

// The paths drawn with equal x and y scale over a metre grid, a start circle and an end square
// on each path, the marks on top, and a legend strip below the plot. Returns PNG bytes.
std::vector<std::uint8_t> DrawTrajectoriesPng(const std::vector<PlotPath>& paths,
                                              const std::vector<PlacedMark>& marks,
                                              const std::string& title, PlotSize size = {});

// One curve against time (seconds, same clock as the marks).
struct TimeSeries {
  std::string label;
  std::vector<double> t_s;
  std::vector<double> values;
  Rgb colour;
  int thickness_px = 2;
};

// One panel of DrawTimePanelsPng: its curves share a y axis (linear from min(0, lowest) or,
// with log_y, logarithmic from 1, values below 1 drawn at the bottom).
struct TimePanel {
  std::string y_title;
  std::vector<TimeSeries> series;
  bool log_y = false;
};

// What every time plot marks: the rare events (dashed vertical lines, coloured by kind; kinds
// with many events, such as contacts, as ticks along the top), the collapse episodes (shaded)
// and the loss (a red line).
struct TimeMarks {
  std::vector<EventMark> events;
  std::vector<std::pair<double, double>> collapses_s;  // (start, end)
  std::optional<double> lost_at_s;
  double origin_s = 0.0;  // the time axis shows t - origin_s
};

// Panels stacked over one time axis, a legend strip of every series label and mark kind under
// the title. Returns PNG bytes.
std::vector<std::uint8_t> DrawTimePanelsPng(const std::vector<TimePanel>& panels,
                                            const TimeMarks& marks, const std::string& title,
                                            PlotSize size = {});

// One curve of DrawLogLogPng: points (x, y), every value > 0, joined by a line (dashed: a
// fitted or reference line, without markers).
struct XySeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  Rgb colour;
  bool dashed = false;
};

// Curves on base-10 logarithmic axes in both x and y (a cost against a size: a power law is a
// straight line), with a legend strip under the title. Returns PNG bytes.
std::vector<std::uint8_t> DrawLogLogPng(const std::vector<XySeries>& series,
                                        const std::string& x_title, const std::string& y_title,
                                        const std::string& title, PlotSize size = {});

// The estimated map over the ground-truth raster in the truth frame, after moving the estimate
// by `truth_T_estimate`: cells known free to the estimate in light grey, true walls in blue,
// estimated walls in red, cells that are both in black; paths (world metres, truth frame) and
// marks on top, a scale bar and a legend strip below. The map covers both rasters, scaled to at
// most `max_side_px` pixels. Throws std::invalid_argument for an empty map. Returns PNG bytes.
std::vector<std::uint8_t> DrawMapOverTruthPng(const OccupancyImage& estimate,
                                              const OccupancyImage& truth,
                                              const Pose2& truth_T_estimate,
                                              const std::vector<PlotPath>& paths = {},
                                              const std::vector<PlacedMark>& marks = {},
                                              int max_side_px = 1000);

// Writes PNG bytes to `path` atomically.
void WritePngFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& png);

}  // namespace dpslam::report
