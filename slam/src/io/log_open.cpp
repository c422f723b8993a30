// Format detection, OpenLog and NextScan (DESIGN.md section 3).

#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "line_reader.hpp"
#include "log_readers.hpp"
#include "number_parsing.hpp"

namespace dpslam {
namespace {

// Message types that only a CARMEN log has (read or skipped).
constexpr std::array<std::string_view, 24> kCarmenKeywords = {
    "PARAM",       "ODOM",        "FLASER",        "RLASER",    "LASER3",     "LASER4",
    "ROBOTLASER1", "ROBOTLASER2", "RAWLASER1",     "RAWLASER2", "RAWLASER3",  "RAWLASER4",
    "TRUEPOS",     "NEFF",        "SYNC",          "GPSNMEA",   "GPSNMEAGGA", "GPSNMEARMC",
    "SONAR",       "BUMPER",      "POSITIONLASER", "IMU",       "VECTORMOVE", "ROBOTVELOCITY"};

bool IsUpperKeyword(std::string_view token) {
  if (token.empty() || !(token[0] >= 'A' && token[0] <= 'Z')) return false;
  return std::all_of(token.begin(), token.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

constexpr int kDetectLines = 1000;

}  // namespace

LogFormat DetectLogFormat(const std::filesystem::path& path) {
  detail::LineSource lines(path);
  std::vector<std::string_view> tokens;
  std::string_view line;
  int messages = 0;
  int comments = 0;
  while (lines.line_number() < kDetectLines && lines.Next(line)) {
    detail::Tokenize(line, tokens);
    if (tokens.empty()) continue;
    if (tokens[0].front() == '#') {
      ++comments;
      continue;
    }
    ++messages;
    const std::string_view keyword = tokens[0];
    if (keyword == "Odometry" || keyword == "Laser") return LogFormat::kNative;
    if (std::find(kCarmenKeywords.begin(), kCarmenKeywords.end(), keyword) !=
        kCarmenKeywords.end()) {
      return LogFormat::kCarmen;
    }
    if (!IsUpperKeyword(keyword)) {
      throw InputError(
          lines.file(), lines.line_number(), "keyword",
          "not a CARMEN or DP-SLAM log: the line starts with " + detail::Quote(keyword));
    }
  }
  if (messages > 0) return LogFormat::kCarmen;  // only message types we skip, all upper case
  if (comments > 0) throw InputError(lines.file(), 0, "", "holds no messages, only comments");
  throw InputError(lines.file(), 0, "", "empty file: not a log");
}

std::unique_ptr<LogReader> OpenLog(const std::filesystem::path& path, LogFormat format) {
  LogReadOptions options;
  options.format = format;
  return OpenLog(path, options);
}

std::unique_ptr<LogReader> OpenLog(const std::filesystem::path& path,
                                   const LogReadOptions& options) {
  const LogFormat format =
      options.format == LogFormat::kAuto ? DetectLogFormat(path) : options.format;
  if (format == LogFormat::kNative) return detail::MakeNativeReader(path);
  return detail::MakeCarmenReader(path, options);
}

std::optional<LaserScan> NextScan(LogReader& reader) {
  while (std::optional<LogRecord> record = reader.Next()) {
    if (auto* scan = std::get_if<LaserScan>(&*record)) return std::move(*scan);
  }
  return std::nullopt;
}

const char* LogFormatName(LogFormat format) {
  switch (format) {
    case LogFormat::kAuto:
      return "auto";
    case LogFormat::kCarmen:
      return "carmen";
    case LogFormat::kNative:
      return "dpslam-native";
  }
  return "unknown";
}

}  // namespace dpslam
