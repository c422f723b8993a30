#pragma once
// The concrete log readers behind OpenLog (private to dpslam_slam).

#include <filesystem>
#include <memory>
#include <utility>

#include "dpslam/io/log_io.hpp"
#include "message_lines.hpp"

namespace dpslam::detail {

// What the line-based readers share: the file, its lines and the statistics they count.
class LineLogReader : public LogReader {
 public:
  const LogReadStats& stats() const final { return stats_; }
  LogFormat format() const final { return format_; }
  const std::filesystem::path& path() const final { return path_; }
  int line_number() const final { return line_.line_number(); }

 protected:
  LineLogReader(std::filesystem::path path, LogFormat format)
      : path_(std::move(path)), format_(format), line_(path_) {}

  std::filesystem::path path_;
  LogFormat format_;
  MessageLines line_;
  LogReadStats stats_;
};

std::unique_ptr<LogReader> MakeCarmenReader(const std::filesystem::path& path,
                                            const LogReadOptions& options);
// Native logs have no time stamps: LogReadOptions::ignore_timestamps changes nothing.
std::unique_ptr<LogReader> MakeNativeReader(const std::filesystem::path& path);

}  // namespace dpslam::detail
