#pragma once
// Loading occupancy maps described by a ROS map_server YAML file (DESIGN.md section 3).

#include <cstdint>
#include <filesystem>

#include "dpslam/memory_budget.hpp"
#include "dpslam/occupancy_image.hpp"

namespace dpslam::cli {

// Bytes per map pixel that scoring a map takes (distance transforms, masks), for the budget.
inline constexpr double kEvalBytesPerPixel = 16.0;

// Reads a map_server YAML (`image`, `resolution`, `origin: [x, y, yaw]`, `occupied_thresh`,
// `free_thresh` required; `negate` optional, default 0; other keys such as `mode` tolerated and
// ignored) and the PGM it names (relative to the YAML's folder), via dpslam::ReadPgm. With
// negate = 1 the pixels are inverted (255 - value) so that the result always follows the
// negate = 0 convention of OccupancyImage. Limits: resolution (0, 100] m, origin x and y within
// +-1e7 m and yaw within +-2 pi, occupied_thresh (0, 1], free_thresh [0, occupied_thresh), the
// image's pixels within `max_memory_bytes` at kEvalBytesPerPixel. Throws InputError naming the
// file, line and key for a missing file, a missing, repeated or malformed key, or a value
// outside its limits.
OccupancyImage LoadMapYaml(const std::filesystem::path& yaml_path,
                           std::uint64_t max_memory_bytes = DefaultMemoryBudget());

}  // namespace dpslam::cli
