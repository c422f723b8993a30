#pragma once
// Occupancy rasters in the ROS map_server convention: an 8-bit PGM plus a YAML description.

#include <cstdint>
#include <filesystem>
#include <string>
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

// Writes `pgm_path` (binary P5) and `yaml_path` (image, resolution, origin, negate, thresholds),
// each atomically. The YAML's `image` is the PGM's file name relative to the YAML.
void WriteOccupancyImage(const OccupancyImage& image, const std::filesystem::path& pgm_path,
                         const std::filesystem::path& yaml_path);

// Reads a binary (P5) or ASCII (P2) PGM; metadata fields keep their defaults.
// Throws InputError on a malformed file.
OccupancyImage ReadPgm(const std::filesystem::path& path);

}  // namespace dpslam
