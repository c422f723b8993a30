#pragma once
// An occupancy raster in the ROS map_server convention (the filter's map, the simulator's truth).
// Reading and writing it as PGM + YAML: dpslam/io/occupancy_image_io.hpp.

#include <cstdint>
#include <vector>

namespace dpslam {

// An 8-bit grey image of a map. Row 0 is the top of the image (largest y); pixel (col, row)
// covers world x in [origin_x + col * res, origin_x + (col + 1) * res) and y likewise counted
// from the bottom row. With negate = 0, occupancy probability = (255 - value) / 255.
struct OccupancyImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // row-major, width * height
  double resolution_m = 0.05;        // metres per pixel
  double origin_x_m = 0.0;           // world pose of the lower-left pixel's corner
  double origin_y_m = 0.0;
  double origin_yaw_rad = 0.0;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;

  static constexpr std::uint8_t kUnknown = 205;
  static constexpr std::uint8_t kFree = 254;
  static constexpr std::uint8_t kOccupied = 0;

  std::uint8_t at(int col, int row) const { return pixels[static_cast<std::size_t>(row) * width + col]; }
};

}  // namespace dpslam
