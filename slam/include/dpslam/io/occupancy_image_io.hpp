#pragma once
// Occupancy rasters as files, in the ROS map_server convention: an 8-bit PGM plus a YAML
// description.

#include <cstdint>
#include <filesystem>

#include "dpslam/memory_budget.hpp"
#include "dpslam/occupancy_image.hpp"

namespace dpslam {

// Writes `pgm_path` (binary P5) and `yaml_path` (image, resolution, origin, negate, thresholds),
// each atomically. The YAML's `image` is the PGM's file name relative to the YAML.
void WriteOccupancyImage(const OccupancyImage& image, const std::filesystem::path& pgm_path,
                         const std::filesystem::path& yaml_path);

// Reads a binary (P5) or ASCII (P2) PGM; metadata fields keep their defaults. Throws
// InputError on a malformed file, or one whose bytes and pixels together exceed `max_bytes`
// (sides at most 1e6 pixels).
OccupancyImage ReadPgm(const std::filesystem::path& path,
                       std::uint64_t max_bytes = kDefaultMaxMemoryBytes);

}  // namespace dpslam
