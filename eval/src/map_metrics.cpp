#include "dpeval/map_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dpeval/distance_transform.hpp"

namespace dpeval {
namespace {

void CheckImage(const OccupancyImage& image, const char* what) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw std::invalid_argument(std::string(what) + ": empty image or pixel count mismatch");
  }
  if (!(image.resolution_m > 0.0)) {
    throw std::invalid_argument(std::string(what) + ": resolution_m must be > 0");
  }
}

Pose2 MapTImage(const OccupancyImage& image) {
  return {image.origin_x_m, image.origin_y_m, image.origin_yaw_rad};
}

// A raster with a margin around a map image, in the image's cells.
struct PaddedGrid {
  int pad = 0;
  int width = 0;
  int height = 0;
  // Index of image cell `cell` in the padded raster, or -1 when outside it.
  std::ptrdiff_t Index(const CellIndex& cell) const {
    const int c = cell.col + pad;
    const int r = cell.row + pad;
    if (c < 0 || r < 0 || c >= width || r >= height) return -1;
    return static_cast<std::ptrdiff_t>(r) * width + c;
  }
  std::size_t Cells() const { return static_cast<std::size_t>(width) * height; }
};

// Squared radii in truth cells, with a little slack for rounding.
struct Radii {
  explicit Radii(const MapMetricsOptions& options)
      : match_d2(options.match_radius_cells * options.match_radius_cells + 1e-9),
        ghost_d2(options.ghost_radius_cells * options.ghost_radius_cells + 1e-9) {}
  double match_d2;
  double ghost_d2;
};

// The true occupied cells on the padded grid; counts them in `metrics`.
std::vector<std::uint8_t> TruthMask(const OccupancyImage& truth, const PaddedGrid& grid,
                                    MapMetrics& metrics) {
  std::vector<std::uint8_t> mask(grid.Cells(), 0);
  for (int row = 0; row < truth.height; ++row) {
    for (int col = 0; col < truth.width; ++col) {
      if (IsOccupied(truth, col, row)) {
        mask[grid.Index({col, row})] = 1;
        ++metrics.truth_occupied_cells;
      }
    }
  }
  return mask;
}

// The estimate's known and occupied cells sampled onto the padded truth grid.
struct EstimateMasks {
  std::vector<std::uint8_t> occupied;
  std::vector<std::uint8_t> known;
};

// Counts the estimate's occupied cells, precise (near a true wall) and ghost (far from every
// one) in `metrics`, and samples its cells onto the truth grid, several samples per cell and
// axis when the estimate is coarser, so that it covers every truth cell.
EstimateMasks ScoreEstimateCells(const OccupancyImage& estimate, const OccupancyImage& truth,
                                 const Pose2& truth_T_estimate, const PaddedGrid& grid,
                                 const std::vector<double>& truth_d2, const Radii& radii,
                                 MapMetrics& metrics) {
  const int samples =
      std::max(1, static_cast<int>(std::ceil(estimate.resolution_m / truth.resolution_m - 1e-9)));
  EstimateMasks masks{std::vector<std::uint8_t>(grid.Cells(), 0),
                      std::vector<std::uint8_t>(grid.Cells(), 0)};
  const Pose2 truth_T_est_image = truth_T_estimate * MapTImage(estimate);
  for (int row = 0; row < estimate.height; ++row) {
    for (int col = 0; col < estimate.width; ++col) {
      if (!IsKnown(estimate, col, row)) continue;
      const bool occupied = IsOccupied(estimate, col, row);
      if (occupied) {
        ++metrics.estimate_occupied_cells;
        const std::ptrdiff_t index =
            grid.Index(CellAt(truth, truth_T_estimate * CellCenter(estimate, col, row)));
        const double d2 = index < 0 ? radii.ghost_d2 + 1.0 : truth_d2[index];
        if (d2 <= radii.match_d2) ++metrics.precise_cells;
        if (d2 > radii.ghost_d2) ++metrics.ghost_cells;
      }
      const double row_from_bottom = estimate.height - 1 - row;
      for (int sy = 0; sy < samples; ++sy) {
        for (int sx = 0; sx < samples; ++sx) {
          const Point2 local{(col + (sx + 0.5) / samples) * estimate.resolution_m,
                             (row_from_bottom + (sy + 0.5) / samples) * estimate.resolution_m};
          const std::ptrdiff_t index = grid.Index(CellAt(truth, truth_T_est_image * local));
          if (index < 0) continue;
          masks.known[index] = 1;
          if (occupied) masks.occupied[index] = 1;
        }
      }
    }
  }
  return masks;
}

// Precision, ghost share, recall and F1 from the counts.
void SetRates(MapMetrics& metrics) {
  if (metrics.estimate_occupied_cells > 0) {
    const double n = static_cast<double>(metrics.estimate_occupied_cells);
    metrics.precision = static_cast<double>(metrics.precise_cells) / n;
    metrics.ghost_share = static_cast<double>(metrics.ghost_cells) / n;
  }
  if (metrics.seen_truth_cells > 0) {
    metrics.recall =
        static_cast<double>(metrics.recalled_cells) / static_cast<double>(metrics.seen_truth_cells);
  }
  if (metrics.precision && metrics.recall) {
    const double sum = *metrics.precision + *metrics.recall;
    metrics.f1 = sum > 0.0 ? 2.0 * *metrics.precision * *metrics.recall / sum : 0.0;
  }
}

}  // namespace

bool IsOccupied(const OccupancyImage& image, int col, int row) {
  return static_cast<double>(image.at(col, row)) <= 255.0 * (1.0 - image.occupied_thresh);
}

bool IsKnown(const OccupancyImage& image, int col, int row) {
  return image.at(col, row) != OccupancyImage::kUnknown;
}

Point2 CellCenter(const OccupancyImage& image, int col, int row) {
  const double local_x = (col + 0.5) * image.resolution_m;
  const double local_y = (image.height - 1 - row + 0.5) * image.resolution_m;
  return MapTImage(image) * Point2{local_x, local_y};
}

CellIndex CellAt(const OccupancyImage& image, const Point2& map_point) {
  const Point2 local = MapTImage(image).Inverse() * map_point;
  const int col = static_cast<int>(std::floor(local.x / image.resolution_m));
  const int row_from_bottom = static_cast<int>(std::floor(local.y / image.resolution_m));
  return {col, image.height - 1 - row_from_bottom};
}

bool Contains(const OccupancyImage& image, const CellIndex& cell) {
  return cell.col >= 0 && cell.row >= 0 && cell.col < image.width && cell.row < image.height;
}

std::vector<Point2> ScanEndpoints(std::span<const LaserScan> scans,
                                  std::span<const Pose2> map_T_robot) {
  if (scans.size() != map_T_robot.size()) {
    throw std::invalid_argument("ScanEndpoints: one pose per scan needed");
  }
  std::vector<Point2> endpoints;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const LaserScan& scan = scans[s];
    const Pose2 map_T_laser = map_T_robot[s] * scan.robot_T_laser;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (scan.IsNoReturn(i)) continue;
      const double angle = scan.BeamAngle(i);
      const double r = scan.ranges_m[i];
      endpoints.push_back(map_T_laser * Point2{r * std::cos(angle), r * std::sin(angle)});
    }
  }
  return endpoints;
}

MapMetrics ComputeMapMetrics(const OccupancyImage& estimate, const OccupancyImage& truth,
                             const Pose2& truth_T_estimate, const MapMetricsOptions& options,
                             std::span<const Point2> seen_endpoints) {
  CheckImage(estimate, "ComputeMapMetrics: estimate");
  CheckImage(truth, "ComputeMapMetrics: truth");
  if (!(options.match_radius_cells >= 0.0) ||
      !(options.ghost_radius_cells >= options.match_radius_cells) ||
      !(options.seen_radius_cells >= 0.0)) {
    throw std::invalid_argument(
        "MapMetricsOptions: need 0 <= match_radius_cells <= ghost_radius_cells and "
        "seen_radius_cells >= 0");
  }
  MapMetrics metrics;
  // Everything is measured on the truth raster plus a margin wider than the ghost radius, so
  // that an estimated wall just outside the truth raster still gets its exact distance.
  PaddedGrid grid;
  grid.pad = static_cast<int>(std::ceil(options.ghost_radius_cells)) + 2;
  grid.width = truth.width + 2 * grid.pad;
  grid.height = truth.height + 2 * grid.pad;
  const Radii radii(options);
  const std::vector<std::uint8_t> truth_mask = TruthMask(truth, grid, metrics);
  const std::vector<double> truth_d2 =
      SquaredDistanceTransform(truth_mask, grid.width, grid.height);
  const EstimateMasks est =
      ScoreEstimateCells(estimate, truth, truth_T_estimate, grid, truth_d2, radii, metrics);
  // What the laser saw: around the true endpoints, or else near the estimate's known cells.
  std::vector<double> seen_d2;
  double seen_limit_d2 = radii.match_d2;
  if (!seen_endpoints.empty()) {
    std::vector<std::uint8_t> endpoint_mask(grid.Cells(), 0);
    for (const Point2& p : seen_endpoints) {
      const std::ptrdiff_t index = grid.Index(CellAt(truth, p));
      if (index >= 0) endpoint_mask[index] = 1;
    }
    seen_d2 = SquaredDistanceTransform(endpoint_mask, grid.width, grid.height);
    seen_limit_d2 = options.seen_radius_cells * options.seen_radius_cells + 1e-9;
    metrics.seen_from_endpoints = true;
  } else {
    seen_d2 = SquaredDistanceTransform(est.known, grid.width, grid.height);
  }
  const std::vector<double> occupied_d2 =
      SquaredDistanceTransform(est.occupied, grid.width, grid.height);
  for (std::size_t i = 0; i < grid.Cells(); ++i) {
    if (truth_mask[i] == 0 || !(seen_d2[i] <= seen_limit_d2)) continue;
    ++metrics.seen_truth_cells;
    if (occupied_d2[i] <= radii.match_d2) ++metrics.recalled_cells;
  }
  SetRates(metrics);
  return metrics;
}

CrispnessResult ComputeCrispness(const OccupancyImage& map, std::span<const LaserScan> scans,
                                 std::span<const Pose2> map_T_robot) {
  CheckImage(map, "ComputeCrispness: map");
  if (scans.size() != map_T_robot.size()) {
    throw std::invalid_argument("ComputeCrispness: one pose per scan needed");
  }
  std::vector<std::uint8_t> mask(map.pixels.size(), 0);
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      mask[static_cast<std::size_t>(row) * map.width + col] = IsOccupied(map, col, row) ? 1 : 0;
    }
  }
  const std::vector<double> d2 = SquaredDistanceTransform(mask, map.width, map.height);
  CrispnessResult result;
  const std::vector<Point2> endpoints = ScanEndpoints(scans, map_T_robot);
  std::size_t beams = 0;
  for (const LaserScan& scan : scans) beams += scan.size();
  result.no_return = beams - endpoints.size();
  std::vector<double> distances_m;
  for (const Point2& endpoint : endpoints) {
    const CellIndex cell = CellAt(map, endpoint);
    if (!Contains(map, cell)) {
      ++result.outside_map;
      continue;
    }
    const double cell_d2 = d2[static_cast<std::size_t>(cell.row) * map.width + cell.col];
    if (!std::isfinite(cell_d2)) continue;  // a map without occupied cells
    distances_m.push_back(std::sqrt(cell_d2) * map.resolution_m);
  }
  result.endpoints = distances_m.size();
  if (distances_m.empty()) return result;
  double sum = 0.0;
  for (double d : distances_m) sum += d;
  result.mean_m = sum / static_cast<double>(distances_m.size());
  const auto middle = distances_m.begin() + static_cast<std::ptrdiff_t>(distances_m.size() / 2);
  std::nth_element(distances_m.begin(), middle, distances_m.end());
  result.median_m = *middle;
  if (distances_m.size() % 2 == 0) {  // the mean of the two middle values
    result.median_m = 0.5 * (*middle + *std::max_element(distances_m.begin(), middle));
  }
  return result;
}

}  // namespace dpeval
