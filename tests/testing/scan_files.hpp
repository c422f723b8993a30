#pragma once
// Reading the scans of a log for tests (through the library's readers).

#include <cstddef>
#include <filesystem>
#include <vector>

#include "dpslam/io/log_io.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam::testing {

// The first `max_scans` scans of the log at `path` (all if max_scans == 0).
inline std::vector<LaserScan> ReadScans(const std::filesystem::path& path,
                                        std::size_t max_scans = 0) {
  std::vector<LaserScan> scans;
  auto reader = OpenLog(path);
  while (max_scans == 0 || scans.size() < max_scans) {
    auto scan = NextScan(*reader);
    if (!scan) break;
    scans.push_back(std::move(*scan));
  }
  return scans;
}

inline std::filesystem::path Loop5Path() {
  return std::filesystem::path(DPSLAM_SHARED_DATA_DIR) / "dpslam" / "loop5.log";
}

}  // namespace dpslam::testing
