#pragma once
// Pictures of maps: an occupancy image with trajectories drawn over it, as PNG.
// (Implemented with OpenCV; OpenCV headers stay out of this header.)

#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"

namespace dpslam::report {

// A path drawn over a map, in the map's world frame (metres).
struct MapOverlay {
  std::vector<Pose2> path;
  std::array<std::uint8_t, 3> rgb = {220, 30, 30};
  int thickness_px = 1;
};

// Renders `image` (grey levels as stored; unknown 205) in colour with the overlays drawn as
// polylines and the last pose of each marked, scaled up by `scale` (>= 1), and writes it as a PNG
// atomically. Throws std::runtime_error if encoding or writing fails.
void WriteMapPng(const OccupancyImage& image, const std::vector<MapOverlay>& overlays,
                 const std::filesystem::path& png_path, int scale = 1);

}  // namespace dpslam::report
