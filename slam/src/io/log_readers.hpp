#pragma once
// The concrete log readers behind OpenLog (private to dpslam_slam).

#include <filesystem>
#include <memory>

#include "dpslam/io/log_io.hpp"

namespace dpslam::detail {

std::unique_ptr<LogReader> MakeCarmenReader(const std::filesystem::path& path);
std::unique_ptr<LogReader> MakeNativeReader(const std::filesystem::path& path);

// FLASER/native beam geometry: 180 degrees centred on the heading (log_io.hpp).
void SetHalfCircleBeams(LaserScan& scan);

}  // namespace dpslam::detail
