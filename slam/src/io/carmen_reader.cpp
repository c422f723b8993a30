// The CARMEN log reader (DESIGN.md section 3; conventions documented in log_io.hpp).

#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "line_reader.hpp"
#include "log_readers.hpp"
#include "number_parsing.hpp"

namespace dpslam::detail {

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

namespace {

bool IsKeyword(std::string_view token) {
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (token.empty() || !alpha(token[0])) return false;
  for (char c : token) {
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  }
  return true;
}

// Time per message stream; going back by more than this is an error (log_io.hpp).
struct StreamClock {
  std::optional<double> last_s;
};

class CarmenReader final : public LogReader {
 public:
  explicit CarmenReader(std::filesystem::path path) : path_(std::move(path)), lines_(path_) {}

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
      if (!IsKeyword(keyword)) {
        Fail("keyword", Quote(keyword) + " is not a message keyword");
      }
      std::string key(keyword);
      ++stats_.message_counts[key];
      if (keyword == "FLASER") return ParseFlaser();
      if (keyword == "ODOM") return ParseOdom();
      if (keyword == "PARAM") return ParseParam();
      if (keyword == "TRUEPOS") return ParseTruePos();
      if (keyword == "ROBOTLASER1") return ParseRobotLaser1();
      ++stats_.skipped_counts[key];
    }
    return std::nullopt;
  }

  const LogReadStats& stats() const override { return stats_; }
  LogFormat format() const override { return LogFormat::kCarmen; }
  const std::filesystem::path& path() const override { return path_; }

 private:
  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw InputError(lines_.file(), lines_.line_number(), field, message);
  }

  double Number(std::size_t index, const char* field) const {
    double value = 0.0;
    if (!ParseDouble(tokens_[index], value))
      Fail(field, Quote(tokens_[index]) + " is not a number");
    return value;
  }

  double Finite(std::size_t index, const char* field) const {
    const double value = Number(index, field);
    if (!std::isfinite(value)) Fail(field, Quote(tokens_[index]) + " is not a finite number");
    return value;
  }

  Pose2 PoseAt(std::size_t index, const char* x, const char* y, const char* theta) const {
    return {Finite(index, x), Finite(index + 1, y), Finite(index + 2, theta)};
  }

  // Checks a fixed-size message: `fields` names every field after the keyword.
  void ExpectFields(const std::vector<const char*>& fields) const {
    const std::size_t expected = fields.size() + 1;
    if (tokens_.size() < expected) {
      Fail(fields[tokens_.size() - 1], "line ends early: " + std::string(tokens_[0]) + " needs " +
                                           std::to_string(expected) + " fields, found " +
                                           std::to_string(tokens_.size()) + " (truncated line?)");
    }
    if (tokens_.size() > expected) {
      Fail(std::string(tokens_[0]), "too many fields: " + std::string(tokens_[0]) + " needs " +
                                        std::to_string(expected) + ", found " +
                                        std::to_string(tokens_.size()));
    }
  }

  // Reads `ipc_timestamp hostname logger_timestamp` at `index` and checks the stream's clock.
  MessageStamp StampAt(std::size_t index, StreamClock* clock) const {
    MessageStamp stamp;
    stamp.ipc_timestamp_s = Finite(index, "ipc_timestamp");
    stamp.hostname = std::string(tokens_[index + 1]);
    stamp.logger_timestamp_s = Finite(index + 2, "logger_timestamp");
    // A stamp of exactly 0 means "not stamped" (aces-corrected follows every FLASER with an ODOM
    // stamped 0); it is kept as read but neither checked nor used as the stream's time.
    if (clock != nullptr && stamp.ipc_timestamp_s != 0.0) {
      if (clock->last_s && stamp.ipc_timestamp_s < *clock->last_s - kLogTimeTolerance_s) {
        Fail("ipc_timestamp", "time goes backwards by " +
                                  FormatDouble(*clock->last_s - stamp.ipc_timestamp_s) +
                                  " s (from " + FormatDouble(*clock->last_s) + " to " +
                                  FormatDouble(stamp.ipc_timestamp_s) + "; tolerance " +
                                  FormatDouble(kLogTimeTolerance_s) + " s)");
      }
      clock->last_s = stamp.ipc_timestamp_s;
    }
    return stamp;
  }

  // Reads `count` ranges from `index`; names the beam in errors. NaN/inf are kept (no return).
  void RangesAt(std::size_t index, std::size_t count, std::vector<double>& out,
                const char* name) const {
    out.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      if (!ParseDouble(tokens_[index + i], out[i])) {
        Fail(std::string(name) + "[" + std::to_string(i) + "]",
             Quote(tokens_[index + i]) + " is not a number");
      }
    }
  }

  std::size_t CountAt(std::size_t index, const char* field) const {
    std::size_t count = 0;
    if (!ParseCount(tokens_[index], count)) {
      Fail(field, Quote(tokens_[index]) + " is not a count (a non-negative integer)");
    }
    return count;
  }

  void CountScan(const LaserScan& scan) {
    ++stats_.scans;
    stats_.readings += scan.ranges_m.size();
    stats_.no_return_readings += scan.CountNoReturn();
  }

  // PARAM name value [ipc_timestamp] hostname logger_timestamp. Old logs (aces) omit the ipc
  // timestamp; then both stamps take the logger's. A value may hold spaces (joined by one).
  LogRecord ParseParam() {
    if (tokens_.size() < 3) {
      Fail(tokens_.size() < 2 ? "name" : "value",
           "line ends early: PARAM needs a name and a value");
    }
    ParamRecord param;
    param.name = std::string(tokens_[1]);
    std::size_t value_end = tokens_.size();
    double number = 0.0;
    const std::size_t n = tokens_.size();
    if (n >= 6 && ParseDouble(tokens_[n - 3], number) && ParseDouble(tokens_[n - 1], number)) {
      param.stamp = StampAt(n - 3, nullptr);
      value_end = n - 3;
    } else if (n >= 5 && !ParseDouble(tokens_[n - 2], number) &&
               ParseDouble(tokens_[n - 1], number)) {
      param.stamp.hostname = std::string(tokens_[n - 2]);
      param.stamp.logger_timestamp_s = Finite(n - 1, "logger_timestamp");
      param.stamp.ipc_timestamp_s = param.stamp.logger_timestamp_s;
      value_end = n - 2;
    }
    for (std::size_t i = 2; i < value_end; ++i) {
      if (i > 2) param.value += ' ';
      param.value += tokens_[i];
    }
    if (param.name == kParamFrontLaserMaxRange) {
      double value = 0.0;
      if (!ParseDouble(param.value, value) || !(value > 0.0)) {
        Fail(kParamFrontLaserMaxRange, Quote(param.value) + " is not a positive range in metres");
      }
      front_laser_max_range_m_ = value;
    } else if (param.name == kParamFrontLaserResolution) {
      double value = 0.0;
      if (!ParseDouble(param.value, value) || !(value > 0.0) || !std::isfinite(value)) {
        Fail(kParamFrontLaserResolution,
             Quote(param.value) + " is not a positive angle in degrees");
      }
      front_laser_resolution_rad_ = value * std::numbers::pi / 180.0;
    } else if (param.name == kParamFrontLaserOffset) {
      double value = 0.0;
      if (!ParseDouble(param.value, value) || !std::isfinite(value)) {
        Fail(kParamFrontLaserOffset, Quote(param.value) + " is not a number of metres");
      }
      front_laser_offset_m_ = value;
      front_laser_offset_seen_ = true;
    }
    return param;
  }

  LogRecord ParseOdom() {
    ExpectFields(
        {"x", "y", "theta", "tv", "rv", "accel", "ipc_timestamp", "hostname", "logger_timestamp"});
    OdometryReading odom;
    odom.odom_T_robot = PoseAt(1, "x", "y", "theta");
    odom.translational_velocity_mps = Finite(4, "tv");
    odom.rotational_velocity_radps = Finite(5, "rv");
    odom.acceleration_mps2 = Finite(6, "accel");
    odom.stamp = StampAt(7, &odom_clock_);
    return odom;
  }

  LogRecord ParseTruePos() {
    ExpectFields({"true_x", "true_y", "true_theta", "odom_x", "odom_y", "odom_theta",
                  "ipc_timestamp", "hostname", "logger_timestamp"});
    TruePoseReading truth;
    truth.world_T_robot = PoseAt(1, "true_x", "true_y", "true_theta");
    truth.odom_T_robot = PoseAt(4, "odom_x", "odom_y", "odom_theta");
    truth.stamp = StampAt(7, &truth_clock_);
    return truth;
  }

  // FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
  LogRecord ParseFlaser() {
    if (tokens_.size() < 2) Fail("num_readings", "line ends early: FLASER needs num_readings");
    const std::size_t n = CountAt(1, "num_readings");
    const std::size_t expected = n + 11;
    if (tokens_.size() != expected) {
      Fail("num_readings", "FLASER says " + std::to_string(n) + " readings, so the line needs " +
                               std::to_string(expected) + " fields, but it has " +
                               std::to_string(tokens_.size()) +
                               " (beam count disagrees with the numbers, or truncated line)");
    }
    LaserScan scan;
    scan.kind = LaserMessageKind::kFlaser;
    RangesAt(2, n, scan.ranges_m, "range");
    SetHalfCircleBeams(scan);
    // A stated resolution that disagrees with the 180-degree rule wins; the beams are then
    // centred on the heading.
    if (front_laser_resolution_rad_ && n > 1 &&
        std::abs(*front_laser_resolution_rad_ - scan.angle_increment_rad) > 1e-6) {
      scan.angle_increment_rad = *front_laser_resolution_rad_;
      scan.start_angle_rad = -0.5 * static_cast<double>(n - 1) * scan.angle_increment_rad;
    }
    scan.max_range_m = front_laser_max_range_m_;
    scan.robot_T_laser = Pose2{front_laser_offset_m_, 0.0, 0.0};
    scan.has_mounting = front_laser_offset_seen_;
    scan.logged_laser_pose = PoseAt(n + 2, "x", "y", "theta");
    scan.odom_T_robot = PoseAt(n + 5, "odom_x", "odom_y", "odom_theta");
    scan.has_odometry = true;
    scan.has_timestamp = true;
    scan.stamp = StampAt(n + 8, &laser_clock_);
    CountScan(scan);
    return scan;
  }

  // ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
  //   n r1..rn n_remissions rem.. laser_x laser_y laser_theta robot_x robot_y robot_theta
  //   tv rv forward_safety_dist side_safety_dist turn_axis ipc_timestamp hostname logger_timestamp
  LogRecord ParseRobotLaser1() {
    if (tokens_.size() < 9) {
      static const char* const kNames[] = {"laser_type",     "start_angle", "fov",
                                           "angular_res",    "max_range",   "accuracy",
                                           "remission_mode", "num_readings"};
      Fail(kNames[tokens_.size() - 1],
           "line ends early: ROBOTLASER1 needs at least 26 fields, "
           "found " +
               std::to_string(tokens_.size()));
    }
    LaserScan scan;
    scan.kind = LaserMessageKind::kRobotLaser1;
    if (!ParseInt(tokens_[1], scan.laser_type)) {
      Fail("laser_type", Quote(tokens_[1]) + " is not an integer");
    }
    scan.start_angle_rad = Finite(2, "start_angle");
    scan.fov_rad = Finite(3, "fov");
    scan.angle_increment_rad = Finite(4, "angular_res");
    scan.max_range_m = Number(5, "max_range");
    if (!(scan.max_range_m > 0.0)) Fail("max_range", "must be a positive number of metres");
    scan.accuracy_m = Number(6, "accuracy");
    if (!ParseInt(tokens_[7], scan.remission_mode)) {
      Fail("remission_mode", Quote(tokens_[7]) + " is not an integer");
    }
    const std::size_t n = CountAt(8, "num_readings");
    // Without remissions the line needs n + 24 fields; n_remissions sits at 9 + n.
    if (tokens_.size() < n + 24) {
      Fail("num_readings", "ROBOTLASER1 says " + std::to_string(n) +
                               " readings, so the line needs at least " + std::to_string(n + 24) +
                               " fields, but it has " + std::to_string(tokens_.size()) +
                               " (beam count disagrees with the numbers, or truncated line)");
    }
    RangesAt(9, n, scan.ranges_m, "range");
    const std::size_t m = CountAt(9 + n, "num_remissions");
    const std::size_t expected = n + m + 24;
    if (tokens_.size() != expected) {
      Fail("num_remissions", "ROBOTLASER1 says " + std::to_string(n) + " readings and " +
                                 std::to_string(m) + " remissions, so the line needs " +
                                 std::to_string(expected) + " fields, but it has " +
                                 std::to_string(tokens_.size()));
    }
    RangesAt(10 + n, m, scan.remissions, "remission");
    const std::size_t tail = 10 + n + m;
    scan.logged_laser_pose = PoseAt(tail, "laser_x", "laser_y", "laser_theta");
    scan.odom_T_robot = PoseAt(tail + 3, "robot_x", "robot_y", "robot_theta");
    scan.has_odometry = true;
    scan.translational_velocity_mps = Finite(tail + 6, "tv");
    scan.rotational_velocity_radps = Finite(tail + 7, "rv");
    scan.forward_safety_dist_m = Number(tail + 8, "forward_safety_dist");
    scan.side_safety_dist_m = Number(tail + 9, "side_safety_dist");
    scan.turn_axis = Number(tail + 10, "turn_axis");
    scan.robot_T_laser = Pose2{front_laser_offset_m_, 0.0, 0.0};
    scan.has_mounting = front_laser_offset_seen_;
    scan.has_timestamp = true;
    scan.stamp = StampAt(tail + 11, &laser_clock_);
    CountScan(scan);
    return scan;
  }

  std::filesystem::path path_;
  LineSource lines_;
  std::vector<std::string_view> tokens_;
  LogReadStats stats_;
  double front_laser_max_range_m_ = kDefaultFlaserMaxRange_m;
  double front_laser_offset_m_ = 0.0;
  bool front_laser_offset_seen_ = false;  // a robot_frontlaser_offset PARAM was read
  std::optional<double> front_laser_resolution_rad_;
  StreamClock laser_clock_;
  StreamClock odom_clock_;
  StreamClock truth_clock_;
};

}  // namespace

std::unique_ptr<LogReader> MakeCarmenReader(const std::filesystem::path& path) {
  return std::make_unique<CarmenReader>(path);
}

}  // namespace dpslam::detail
