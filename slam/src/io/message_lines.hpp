#pragma once
// The line loop that the text log readers (CARMEN, DP-SLAM native) share, written once:
// streaming, blank and `#` comment lines, tokens, line numbers, and fields read by index with
// errors that name the file, the line and the field (private to dpslam_slam).

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dpslam/io/log_io.hpp"
#include "line_reader.hpp"

namespace dpslam::detail {

class MessageLines {
 public:
  explicit MessageLines(const std::filesystem::path& path);

  // Moves to the next message line (blank and comment lines are skipped and counted in
  // `stats`, as is every line); false at the end of the file.
  bool Next(LogReadStats& stats);

  std::size_t size() const { return tokens_.size(); }
  std::string_view operator[](std::size_t index) const { return tokens_[index]; }
  int line_number() const { return lines_.line_number(); }
  const std::string& file() const { return lines_.file(); }

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const;

  // Field `index` as a double; NaN and inf are numbers.
  double Number(std::size_t index, const char* field) const;
  // ... that must be finite and within [lo, hi] (`unit` names the unit in the message).
  double Within(std::size_t index, const char* field, double lo, double hi, const char* unit) const;
  // ... that must be finite (fields kept as read that nothing computes with).
  double Finite(std::size_t index, const char* field) const;
  // A pose triple x y theta at `index`, within kMaxLogCoordinate_m and kMaxLogAngle_rad.
  Pose2 PoseAt(std::size_t index, const char* x, const char* y, const char* theta) const;
  // A beam count in 0..kMaxLogBeams.
  std::size_t BeamCountAt(std::size_t index, const char* field) const;
  // Checks that a line whose counts say `says` ("5 readings") has `expected` fields; the
  // error names `field` (the count).
  void ExpectFields(const char* field, const std::string& says, std::size_t expected) const;
  // `count` readings from `index`, kept as read (NaN, inf, negative: no return).
  void RangesAt(std::size_t index, std::size_t count, std::vector<double>& out,
                const char* name) const;

 private:
  LineSource lines_;
  std::vector<std::string_view> tokens_;
};

// The beam geometry of FLASER and native scans: 180 degrees centred on the heading (log_io.hpp).
void SetHalfCircleBeams(LaserScan& scan);

// A stamp that holds a record's place instead of a time: both timestamps = `index` (the scan
// index, as in native logs and with LogReadOptions::ignore_timestamps).
MessageStamp IndexStamp(std::size_t index);

// Counts a scan's beams and no-return readings in `stats`.
void CountScan(const LaserScan& scan, LogReadStats& stats);

}  // namespace dpslam::detail
