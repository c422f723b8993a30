#pragma once
// Map quality against a ground-truth occupancy raster (DESIGN.md section 6), and the
// crispness of a map for logs without ground truth.
//
// Cell classes (map_server convention, negate = 0): a pixel is occupied when its occupancy
// probability (255 - value) / 255 is at least the image's occupied_thresh, i.e. value <=
// 255 * (1 - occupied_thresh); it is unknown when its value is 205 (OccupancyImage::kUnknown);
// every other value is known (observed). Distances are measured in truth cells, centre to
// centre.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpeval {

using dpslam::LaserScan;
using dpslam::OccupancyImage;
using dpslam::Point2;
using dpslam::Pose2;

// True when pixel (col, row) of `image` is occupied (see the file comment).
bool IsOccupied(const OccupancyImage& image, int col, int row);
// True when pixel (col, row) of `image` is not the unknown value 205.
bool IsKnown(const OccupancyImage& image, int col, int row);

// The centre of pixel (col, row) in the map frame, metres (origin pose and yaw applied).
Point2 CellCenter(const OccupancyImage& image, int col, int row);
// The pixel that contains `map_point` (metres, map frame) as {col, row}; may lie outside the
// image (check with Contains).
struct CellIndex {
  int col = 0;
  int row = 0;
};
CellIndex CellAt(const OccupancyImage& image, const Point2& map_point);
bool Contains(const OccupancyImage& image, const CellIndex& cell);

struct MapMetricsOptions {
  double match_radius_cells = 2.0;  // precision/recall tolerance, truth cells
  double ghost_radius_cells = 6.0;  // beyond this from any true wall an estimated wall is a ghost
  // With true endpoints (ComputeMapMetrics' `seen_endpoints`): a true occupied cell counts as
  // seen when an endpoint lies in a cell within this distance (the 3 x 3 block around it, so
  // that a surface on a cell boundary is seen whichever side the raster drew it on).
  double seen_radius_cells = 1.5;
};

struct MapMetrics {
  std::size_t estimate_occupied_cells = 0;  // estimated occupied pixels
  std::size_t precise_cells = 0;      // ... within match_radius_cells of a true occupied cell
  std::size_t ghost_cells = 0;        // ... more than ghost_radius_cells from any
  std::size_t truth_occupied_cells = 0;
  std::size_t seen_truth_cells = 0;   // true occupied cells the laser saw (see below)
  std::size_t recalled_cells = 0;     // ... of those, with an estimated occupied cell nearby
  std::optional<double> precision;    // precise / estimate_occupied
  std::optional<double> recall;       // recalled / seen_truth
  std::optional<double> f1;           // 2 P R / (P + R)
  std::optional<double> ghost_share;  // ghost / estimate_occupied
  bool seen_from_endpoints = false;   // "seen" from true endpoints, not the estimate's coverage
};

// Compares `estimate` with `truth` after moving the estimate's map frame into the truth's by
// `truth_T_estimate` (the trajectory alignment; identity in simulation without alignment).
// Resolutions and origins may differ: estimate cells are sampled at the truth resolution
// (several samples per cell when the estimate is coarser), so neither direction leaves holes.
// Precision: share of estimated occupied pixels within match_radius_cells of a true occupied
// cell. Recall: among the true occupied cells the laser saw, the share with an estimated
// occupied cell within match_radius_cells. What the laser saw: with `seen_endpoints` (the scan
// endpoints placed by the true trajectory, truth map frame, metres), the true occupied cells
// within seen_radius_cells of an endpoint's cell; without them (no log or no truth
// trajectory), the true occupied cells with a known estimate cell within match_radius_cells,
// which also counts the backs of walls and the insides of solid objects that beams through the
// map's free space pass by (dropped readings are traced as free space to max range).
// Ghost share: share of estimated occupied pixels farther than ghost_radius_cells from every
// true occupied cell (estimated cells outside the truth raster count as such when that far
// from it). Throws std::invalid_argument for an empty image or a non-positive resolution.
MapMetrics ComputeMapMetrics(const OccupancyImage& estimate, const OccupancyImage& truth,
                             const Pose2& truth_T_estimate, const MapMetricsOptions& options = {},
                             std::span<const Point2> seen_endpoints = {});

// The endpoints of every beam with a return (LaserScan::IsNoReturn false), placed by
// `map_T_robot` (one pose per scan, same order) and each scan's robot_T_laser, metres.
// Throws std::invalid_argument when the spans differ in length.
std::vector<Point2> ScanEndpoints(std::span<const LaserScan> scans,
                                  std::span<const Pose2> map_T_robot);

struct CrispnessResult {
  std::size_t endpoints = 0;        // endpoints scored
  std::size_t no_return = 0;        // beams skipped as no return
  std::size_t outside_map = 0;      // endpoints outside the map raster (skipped)
  std::optional<double> mean_m;     // mean distance to the nearest occupied cell centre
  std::optional<double> median_m;   // of the same distances
};

// Crispness (DESIGN.md section 6): the mean distance, in metres, of the scan endpoints placed
// by `map_T_robot` (one pose per scan, same order) to the nearest occupied cell of `map`.
// No-return beams are skipped and counted. Throws std::invalid_argument when the spans differ
// in length or the map is empty.
CrispnessResult ComputeCrispness(const OccupancyImage& map, std::span<const LaserScan> scans,
                                 std::span<const Pose2> map_T_robot);

}  // namespace dpeval
