#pragma once
// Plots for reports (DESIGN.md section 2, `dpslam run`): trajectories, error over time with
// the rare events marked, and the estimated map over the ground truth. Drawn with OpenCV and
// returned as PNG bytes; OpenCV headers stay out of this header.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dpeval/trajectory_metrics.hpp"
#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"

namespace dpslam::report {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
};

// The colours the report uses for the three trajectories, so that every picture agrees.
inline constexpr Rgb kTruthColour{30, 30, 30};
inline constexpr Rgb kEstimateColour{214, 39, 40};
inline constexpr Rgb kOdometryColour{31, 119, 180};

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

// The paths drawn with equal x and y scale over a metre grid (grid lines at 1, 2 or 5 times a
// power of ten, labelled in metres), a start marker on each path and a legend. An empty path
// list gives an empty plot. Returns PNG bytes.
std::vector<std::uint8_t> DrawTrajectoriesPng(const std::vector<PlotPath>& paths,
                                              const std::string& title, PlotSize size = {});

// A rare event to mark on time plots (from the simulator's events.csv).
struct EventMark {
  double time_s = 0.0;
  std::string kind;  // e.g. "slip", "bump", "encoder_spike", "corrupt_scan"
};

// Error samples of one trajectory against the truth, for DrawErrorOverTimePng.
struct ErrorSeries {
  std::string label;
  std::vector<dpeval::PoseErrorSample> samples;
  Rgb colour;
};

// Two stacked panels against time (seconds, from the earliest sample): position error (m) and
// heading error (deg, signed), one line per series, and a dashed vertical marker at every
// event, coloured by kind with a legend of kinds. Returns PNG bytes.
std::vector<std::uint8_t> DrawErrorOverTimePng(const std::vector<ErrorSeries>& series,
                                               const std::vector<EventMark>& events,
                                               const std::string& title, PlotSize size = {});

// The estimated map over the ground-truth raster in the truth frame, after moving the estimate
// by `truth_T_estimate`: cells known free to the estimate in light grey, true walls in blue,
// estimated walls in red, cells that are both in black; optional paths (world metres, truth
// frame) on top. The canvas covers both maps, scaled down to at most `max_side_px` pixels.
// Returns PNG bytes.
std::vector<std::uint8_t> DrawMapOverTruthPng(const OccupancyImage& estimate,
                                              const OccupancyImage& truth,
                                              const Pose2& truth_T_estimate,
                                              const std::vector<PlotPath>& paths = {},
                                              int max_side_px = 1000);

// Writes PNG bytes to `path` atomically.
void WritePngFile(const std::filesystem::path& path, const std::vector<std::uint8_t>& png);

}  // namespace dpslam::report
