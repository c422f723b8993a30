#pragma once
// The concrete log readers behind OpenLog (private to dpslam_slam).

#include <filesystem>
#include <memory>

#include "dpslam/io/log_io.hpp"

namespace dpslam::detail {

std::unique_ptr<LogReader> MakeCarmenReader(const std::filesystem::path& path,
                                            const LogReadOptions& options);
// Native logs have no time stamps: LogReadOptions::ignore_timestamps changes nothing.
std::unique_ptr<LogReader> MakeNativeReader(const std::filesystem::path& path);

}  // namespace dpslam::detail
