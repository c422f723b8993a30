#pragma once
// Loading occupancy maps described by a ROS map_server YAML file (DESIGN.md section 3).

#include <filesystem>

#include "dpslam/occupancy_image.hpp"

namespace dpslam::cli {

// Reads a map_server YAML (`image`, `resolution`, `origin: [x, y, yaw]`, `occupied_thresh`,
// `free_thresh` required; `negate` optional, default 0; other keys such as `mode` tolerated and
// ignored) and the PGM it names (relative to the YAML's folder), via dpslam::ReadPgm. With
// negate = 1 the pixels are inverted (255 - value) so that the result always follows the
// negate = 0 convention of OccupancyImage. Throws InputError naming the file, line and key for
// a missing file, a missing or malformed key, or a value out of range.
OccupancyImage LoadMapYaml(const std::filesystem::path& yaml_path);

}  // namespace dpslam::cli
