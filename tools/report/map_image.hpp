#pragma once
// map.png of `dpslam map` (issue 15): the occupancy image in grey (walls black, free white,
// unknown 205) with metre axes, a scale bar, the trajectory with its start and end marked and a
// legend below. (Implemented with OpenCV; OpenCV headers stay out of this header.)

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"

namespace dpslam::report {

// A path drawn over a map, in the map's world frame (metres).
struct MapOverlay {
  std::vector<Pose2> path;
  std::array<std::uint8_t, 3> rgb = {220, 30, 30};
  int thickness_px = 1;
  std::string label = "trajectory";
};

// The picture as PNG bytes: the raster scaled up by a whole factor so that its longer side has
// at least `min_side_px` pixels (cells stay square and sharp), the overlays as polylines with a
// circle at the start and a square at the end of each. An image without cells (a log without
// returns) gives a small picture that says so.
std::vector<std::uint8_t> DrawMapPng(const OccupancyImage& image,
                                     const std::vector<MapOverlay>& overlays,
                                     const std::string& title = "Estimated map",
                                     int min_side_px = 700);

// DrawMapPng written to `png_path` atomically. Throws std::runtime_error if encoding or writing
// fails.
void WriteMapPng(const OccupancyImage& image, const std::vector<MapOverlay>& overlays,
                 const std::filesystem::path& png_path, const std::string& title = "Estimated map");

}  // namespace dpslam::report
