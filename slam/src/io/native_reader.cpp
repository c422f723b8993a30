// The DP-SLAM native log reader: `Odometry x y theta` / `Laser n r1..rn` line pairs
// (DESIGN.md section 3; conventions documented in log_io.hpp).

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "line_reader.hpp"
#include "log_readers.hpp"
#include "number_parsing.hpp"

namespace dpslam::detail {
namespace {

class NativeReader final : public LogReader {
 public:
  explicit NativeReader(std::filesystem::path path) : path_(std::move(path)), lines_(path_) {}

  std::optional<LogRecord> Next() override {
    std::string_view line;
    while (lines_.Next(line)) {
      ++stats_.lines;
      Tokenize(line, tokens_);
      if (tokens_.empty()) {
        ++stats_.blank_lines;
        continue;
      }
      if (tokens_[0].front() == '#') {
        ++stats_.comment_lines;
        continue;
      }
      const std::string_view keyword = tokens_[0];
      if (keyword == "Odometry") {
        ++stats_.message_counts["Odometry"];
        return ParseOdometry();
      }
      if (keyword == "Laser") {
        ++stats_.message_counts["Laser"];
        return ParseLaser();
      }
      Fail("keyword", "unknown keyword " + Quote(keyword) +
                          " in a DP-SLAM native log (expected Odometry or Laser)");
    }
    return std::nullopt;
  }

  const LogReadStats& stats() const override { return stats_; }
  LogFormat format() const override { return LogFormat::kNative; }
  const std::filesystem::path& path() const override { return path_; }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(lines_.file(), lines_.line_number(), field, message);
  }

  double Finite(std::size_t index, const char* field) const {
    double value = 0.0;
    if (!ParseDouble(tokens_[index], value))
      Fail(field, Quote(tokens_[index]) + " is not a number");
    if (!std::isfinite(value)) Fail(field, Quote(tokens_[index]) + " is not a finite number");
    return value;
  }

  MessageStamp IndexStamp() const {
    MessageStamp stamp;
    stamp.ipc_timestamp_s = static_cast<double>(stats_.scans);
    stamp.logger_timestamp_s = stamp.ipc_timestamp_s;
    return stamp;
  }

  LogRecord ParseOdometry() {
    static const char* const kNames[] = {"x", "y", "theta"};
    if (tokens_.size() < 4) {
      Fail(kNames[tokens_.size() - 1], "line ends early: Odometry needs 4 fields, found " +
                                           std::to_string(tokens_.size()) + " (truncated line?)");
    }
    if (tokens_.size() > 4) {
      Fail("Odometry",
           "too many fields: Odometry needs 4, found " + std::to_string(tokens_.size()));
    }
    OdometryReading odom;
    odom.odom_T_robot = {Finite(1, "x"), Finite(2, "y"), Finite(3, "theta")};
    odom.stamp = IndexStamp();
    odometry_ = odom.odom_T_robot;
    return odom;
  }

  LogRecord ParseLaser() {
    if (tokens_.size() < 2) Fail("num_readings", "line ends early: Laser needs num_readings");
    std::size_t n = 0;
    if (!ParseCount(tokens_[1], n)) {
      Fail("num_readings", Quote(tokens_[1]) + " is not a count (a non-negative integer)");
    }
    if (tokens_.size() != n + 2) {
      Fail("num_readings", "Laser says " + std::to_string(n) + " readings, so the line needs " +
                               std::to_string(n + 2) + " fields, but it has " +
                               std::to_string(tokens_.size()) +
                               " (beam count disagrees with the numbers, or truncated line)");
    }
    LaserScan scan;
    scan.kind = LaserMessageKind::kNative;
    scan.ranges_m.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!ParseDouble(tokens_[2 + i], scan.ranges_m[i])) {
        Fail("range[" + std::to_string(i) + "]", Quote(tokens_[2 + i]) + " is not a number");
      }
    }
    SetHalfCircleBeams(scan);
    scan.max_range_m = kNativeMaxRange_m;
    scan.has_odometry = odometry_.has_value();
    if (odometry_) {
      scan.odom_T_robot = *odometry_;
      scan.logged_laser_pose = *odometry_;
    }
    scan.has_timestamp = false;
    scan.stamp = IndexStamp();
    ++stats_.scans;
    stats_.readings += n;
    stats_.no_return_readings += scan.CountNoReturn();
    return scan;
  }

  std::filesystem::path path_;
  LineSource lines_;
  std::vector<std::string_view> tokens_;
  LogReadStats stats_;
  std::optional<Pose2> odometry_;
};

}  // namespace

std::unique_ptr<LogReader> MakeNativeReader(const std::filesystem::path& path) {
  return std::make_unique<NativeReader>(path);
}

}  // namespace dpslam::detail
