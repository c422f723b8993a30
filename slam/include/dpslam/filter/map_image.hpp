#pragma once
// The occupancy image of one lineage's map, for any map backend (DESIGN.md section 5; the
// README's "Map image").

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>

#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/occupancy_image.hpp"

namespace dpslam {

// Builds an occupancy image over the cells `for_each_cell` reports: `for_each_cell(f)` must call
// f(cx, cy, const CellStats&) once per observed cell. A cell has value round(254 (1 - p)) with
// p = OccupancyProbability (the chance a beam crossing the cell stops there, from the
// observations alone), so walls are black (0) and traversed space white (254); 205 (unknown)
// only where nothing was observed (an observed cell never takes 205: it becomes 204), with a
// margin of 2 unknown cells. map.yaml keeps map_server's occupied_thresh 0.65 (a crossing beam
// stops with p >= 0.65, rate >= 1.05 stops per cell) and free_thresh 0.196.
template <class ForEachCell>
OccupancyImage OccupancyFromCells(ForEachCell&& for_each_cell, double cells_per_m,
                                  double prior_distance_cells) {
  int min_x = INT_MAX, min_y = INT_MAX, max_x = INT_MIN, max_y = INT_MIN;
  for_each_cell([&](int cx, int cy, const CellStats&) {
    min_x = std::min(min_x, cx);
    min_y = std::min(min_y, cy);
    max_x = std::max(max_x, cx);
    max_y = std::max(max_y, cy);
  });
  OccupancyImage image;
  image.resolution_m = 1.0 / cells_per_m;
  if (min_x > max_x) return image;
  constexpr int kMargin = 2;
  min_x -= kMargin;
  min_y -= kMargin;
  max_x += kMargin;
  max_y += kMargin;
  image.width = max_x - min_x + 1;
  image.height = max_y - min_y + 1;
  image.origin_x_m = min_x / cells_per_m;
  image.origin_y_m = min_y / cells_per_m;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height,
                      OccupancyImage::kUnknown);
  for_each_cell([&](int cx, int cy, const CellStats& stats) {
    const double p = OccupancyProbability(stats, prior_distance_cells);
    const int col = cx - min_x;
    const int row = max_y - cy;
    auto value = static_cast<std::uint8_t>(std::lround(254.0 * (1.0 - p)));
    if (value == OccupancyImage::kUnknown) value = OccupancyImage::kUnknown - 1;  // observed
    image.pixels[static_cast<std::size_t>(row) * image.width + col] = value;
  });
  return image;
}

// The map of lineage `node` of `backend` (any backend with ForEachCellOfLineage).
template <class Backend>
OccupancyImage LineageMap(const Backend& backend, typename Backend::NodeId node,
                          double cells_per_m, double prior_distance_cells) {
  return OccupancyFromCells([&](auto&& f) { backend.ForEachCellOfLineage(node, f); },
                            cells_per_m, prior_distance_cells);
}

}  // namespace dpslam
