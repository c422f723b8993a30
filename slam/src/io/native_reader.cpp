// The DP-SLAM native log reader: `Odometry x y theta` / `Laser n r1..rn` line pairs
// (DESIGN.md section 3; conventions documented in log_io.hpp).

#include <optional>
#include <string>
#include <utility>

#include "dpslam/io/log_io.hpp"
#include "log_readers.hpp"
#include "message_lines.hpp"
#include "number_parsing.hpp"

namespace dpslam::detail {
namespace {

class NativeReader final : public LineLogReader {
 public:
  explicit NativeReader(std::filesystem::path path)
      : LineLogReader(std::move(path), LogFormat::kNative) {}

  std::optional<LogRecord> Next() override {
    while (line_.Next(stats_)) {
      const std::string_view keyword = line_[0];
      if (keyword == "Odometry") {
        ++stats_.message_counts["Odometry"];
        return ParseOdometry();
      }
      if (keyword == "Laser") {
        ++stats_.message_counts["Laser"];
        return ParseLaser();
      }
      line_.Fail("keyword", "unknown keyword " + Quote(keyword) +
                                " in a DP-SLAM native log (expected Odometry or Laser)");
    }
    return std::nullopt;
  }

 private:
  LogRecord ParseOdometry() {
    static const char* const kNames[] = {"x", "y", "theta"};
    if (line_.size() < 4) {
      line_.Fail(kNames[line_.size() - 1], "line ends early: Odometry needs 4 fields, found " +
                                               std::to_string(line_.size()) + " (truncated line?)");
    }
    if (line_.size() > 4) {
      line_.Fail("Odometry",
                 "too many fields: Odometry needs 4, found " + std::to_string(line_.size()));
    }
    OdometryReading odom;
    odom.odom_T_robot = line_.PoseAt(1, "x", "y", "theta");
    odom.stamp = IndexStamp(stats_.scans);
    odometry_ = odom.odom_T_robot;
    return odom;
  }

  LogRecord ParseLaser() {
    if (line_.size() < 2) line_.Fail("num_readings", "line ends early: Laser needs num_readings");
    const std::size_t n = line_.BeamCountAt(1, "num_readings");
    line_.ExpectFields("num_readings", std::to_string(n) + " readings", n + 2);
    LaserScan scan;
    scan.kind = LaserMessageKind::kNative;
    line_.RangesAt(2, n, scan.ranges_m, "range");
    SetHalfCircleBeams(scan);
    scan.max_range_m = kNativeMaxRange_m;
    scan.has_odometry = odometry_.has_value();
    if (odometry_) {
      scan.odom_T_robot = *odometry_;
      scan.logged_laser_pose = *odometry_;
    }
    scan.has_timestamp = false;
    scan.stamp = IndexStamp(stats_.scans);
    CountScan(scan, stats_);
    return scan;
  }

  std::optional<Pose2> odometry_;
};

}  // namespace

std::unique_ptr<LogReader> MakeNativeReader(const std::filesystem::path& path) {
  return std::make_unique<NativeReader>(path);
}

}  // namespace dpslam::detail
