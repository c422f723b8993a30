#include "message_lines.hpp"

#include <cmath>
#include <numbers>

#include "dpslam/error.hpp"
#include "number_parsing.hpp"

namespace dpslam::detail {

MessageLines::MessageLines(const std::filesystem::path& path) : lines_(path) {}

bool MessageLines::Next(LogReadStats& stats) {
  std::string_view line;
  while (lines_.Next(line)) {
    ++stats.lines;
    Tokenize(line, tokens_);
    if (tokens_.empty()) {
      ++stats.blank_lines;
      continue;
    }
    if (tokens_[0].front() == '#') {
      ++stats.comment_lines;
      continue;
    }
    return true;
  }
  return false;
}

void MessageLines::Fail(const std::string& field, const std::string& message) const {
  throw InputError(lines_.file(), lines_.line_number(), field, message);
}

double MessageLines::Number(std::size_t index, const char* field) const {
  double value = 0.0;
  if (!ParseDouble(tokens_[index], value)) Fail(field, Quote(tokens_[index]) + " is not a number");
  return value;
}

double MessageLines::Within(std::size_t index, const char* field, double lo, double hi,
                            const char* unit) const {
  const double value = Number(index, field);
  if (!std::isfinite(value)) Fail(field, Quote(tokens_[index]) + " is not a finite number");
  if (value < lo || value > hi) {
    Fail(field, Quote(tokens_[index]) + " is outside the allowed range [" + FormatDouble(lo) +
                    ", " + FormatDouble(hi) + "] " + unit);
  }
  return value;
}

double MessageLines::Finite(std::size_t index, const char* field) const {
  const double value = Number(index, field);
  if (!std::isfinite(value)) Fail(field, Quote(tokens_[index]) + " is not a finite number");
  return value;
}

Pose2 MessageLines::PoseAt(std::size_t index, const char* x, const char* y,
                           const char* theta) const {
  return {Within(index, x, -kMaxLogCoordinate_m, kMaxLogCoordinate_m, "m"),
          Within(index + 1, y, -kMaxLogCoordinate_m, kMaxLogCoordinate_m, "m"),
          Within(index + 2, theta, -kMaxLogAngle_rad, kMaxLogAngle_rad, "rad")};
}

std::size_t MessageLines::BeamCountAt(std::size_t index, const char* field) const {
  std::size_t count = 0;
  if (!ParseCount(tokens_[index], count, ~std::size_t{0} >> 1)) {
    Fail(field, Quote(tokens_[index]) + " is not a count (a non-negative integer)");
  }
  if (count > kMaxLogBeams) {
    Fail(field, Quote(tokens_[index]) + " is outside the allowed range [0, " +
                    std::to_string(kMaxLogBeams) + "] readings");
  }
  return count;
}

void MessageLines::ExpectFields(const char* field, const std::string& says,
                                std::size_t expected) const {
  if (tokens_.size() == expected) return;
  Fail(field, std::string(tokens_[0]) + " says " + says + ", so the line needs " +
                  std::to_string(expected) + " fields, but it has " +
                  std::to_string(tokens_.size()) +
                  " (the count disagrees with the numbers, or the line is truncated)");
}

void MessageLines::RangesAt(std::size_t index, std::size_t count, std::vector<double>& out,
                            const char* name) const {
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (!ParseDouble(tokens_[index + i], out[i])) {
      Fail(std::string(name) + "[" + std::to_string(i) + "]",
           Quote(tokens_[index + i]) + " is not a number");
    }
  }
}

void SetHalfCircleBeams(LaserScan& scan) {
  const std::size_t n = scan.ranges_m.size();
  scan.start_angle_rad = -std::numbers::pi / 2.0;
  if (n == 0) {
    scan.angle_increment_rad = std::numbers::pi / 180.0;
  } else if (n == 1) {
    scan.start_angle_rad = 0.0;
    scan.angle_increment_rad = 0.0;
  } else if (n % 2 == 0) {
    scan.angle_increment_rad = std::numbers::pi / static_cast<double>(n);
  } else {
    scan.angle_increment_rad = std::numbers::pi / static_cast<double>(n - 1);
  }
}

MessageStamp IndexStamp(std::size_t index) {
  MessageStamp stamp;
  stamp.ipc_timestamp_s = static_cast<double>(index);
  stamp.logger_timestamp_s = stamp.ipc_timestamp_s;
  return stamp;
}

void CountScan(const LaserScan& scan, LogReadStats& stats) {
  ++stats.scans;
  stats.readings += scan.ranges_m.size();
  stats.no_return_readings += scan.CountNoReturn();
}

}  // namespace dpslam::detail
