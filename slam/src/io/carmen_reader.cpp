// The CARMEN log reader (DESIGN.md section 3; conventions documented in log_io.hpp).

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "log_readers.hpp"
#include "message_lines.hpp"
#include "number_parsing.hpp"

namespace dpslam::detail {
namespace {

bool IsKeyword(std::string_view token) {
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (token.empty() || !alpha(token[0])) return false;
  for (char c : token) {
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  }
  return true;
}

// Where the laser pose triple of a well-formed FLASER or ROBOTLASER1 line starts (the robot
// pose follows it), or nullopt for any other line.
std::optional<std::size_t> LaserPoseIndex(const MessageLines& line) {
  std::size_t n = 0;
  if (line[0] == "FLASER") {
    if (line.size() < 2 || !ParseCount(line[1], n) || line.size() != n + 11) return std::nullopt;
    return n + 2;
  }
  std::size_t m = 0;
  if (line[0] == "ROBOTLASER1") {
    if (line.size() < 9 || !ParseCount(line[8], n) || line.size() < n + 24 ||
        !ParseCount(line[9 + n], m) || line.size() != n + m + 24) {
      return std::nullopt;
    }
    return 10 + n + m;
  }
  return std::nullopt;
}

// The mounting that the laser lines' laser pose against their robot pose states, when it
// differs from the pivot meaningfully and consistently over the first laser lines (log_io.hpp).
std::optional<Pose2> ProbeLaserPoseMounting(const std::filesystem::path& path) {
  constexpr std::size_t kMaxProbeLines = 200000;
  MessageLines line(path);
  LogReadStats ignored;
  std::optional<Pose2> first;
  std::size_t probed = 0;
  try {
    while (probed < kMountingProbeScans && ignored.lines < kMaxProbeLines && line.Next(ignored)) {
      const std::optional<std::size_t> at = LaserPoseIndex(line);
      if (!at) continue;
      const Pose2 laser = line.PoseAt(*at, "laser_x", "laser_y", "laser_theta");
      const Pose2 robot = line.PoseAt(*at + 3, "robot_x", "robot_y", "robot_theta");
      const Pose2 mounting = robot.Inverse() * laser;
      ++probed;
      if (!first) {
        first = mounting;
      } else if (std::abs(mounting.x - first->x) > kMountingTolerance_m ||
                 std::abs(mounting.y - first->y) > kMountingTolerance_m ||
                 std::abs(AngleDifference(mounting.theta, first->theta)) > kMountingTolerance_rad) {
        return std::nullopt;
      }
    }
  } catch (const InputError&) {
    // The reader proper reports the bad line; judge by the lines before it.
  }
  if (!first || (std::hypot(first->x, first->y) <= kMountingMinOffset_m &&
                 std::abs(first->theta) <= kMountingMinYaw_rad)) {
    return std::nullopt;
  }
  return first;
}

// Time per message stream; going back by more than the tolerance is an error (log_io.hpp).
struct StreamClock {
  std::optional<double> last_s;
};

class CarmenReader final : public LineLogReader {
 public:
  CarmenReader(std::filesystem::path path, const LogReadOptions& options)
      : LineLogReader(std::move(path), LogFormat::kCarmen),
        ignore_timestamps_(options.ignore_timestamps),
        laser_pose_mounting_(ProbeLaserPoseMounting(path_)) {}

  std::optional<LogRecord> Next() override {
    while (line_.Next(stats_)) {
      const std::string_view keyword = line_[0];
      if (!IsKeyword(keyword)) {
        line_.Fail("keyword", Quote(keyword) + " is not a message keyword");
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

 private:
  // Checks a fixed-size message: `fields` names every field after the keyword.
  void ExpectFields(const std::vector<const char*>& fields) const {
    const std::size_t expected = fields.size() + 1;
    const std::string keyword(line_[0]);
    if (line_.size() < expected) {
      line_.Fail(fields[line_.size() - 1], "line ends early: " + keyword + " needs " +
                                               std::to_string(expected) + " fields, found " +
                                               std::to_string(line_.size()) + " (truncated line?)");
    }
    if (line_.size() > expected) {
      line_.Fail(keyword, "too many fields: " + keyword + " needs " + std::to_string(expected) +
                              ", found " + std::to_string(line_.size()));
    }
  }

  double Timestamp(std::size_t index, const char* field) const {
    if (ignore_timestamps_) return line_.Number(index, field);
    return line_.Within(index, field, 0.0, kMaxLogTimestamp_s, "s");
  }

  // The stream's clock sees `t`: zero stamps are counted and exempt; a step back beyond the
  // tolerance is an error, or counted when the stamps are ignored.
  void Tick(double t, StreamClock& clock) {
    if (t == 0.0) {
      ++stats_.zero_timestamps;
      return;
    }
    if (clock.last_s && t < *clock.last_s - kLogTimeTolerance_s) {
      const double step = *clock.last_s - t;
      if (!ignore_timestamps_) {
        line_.Fail("ipc_timestamp",
                   "time goes backwards by " + FormatDouble(step) + " s (from " +
                       FormatDouble(*clock.last_s) + " to " + FormatDouble(t) + "; tolerance " +
                       FormatDouble(kLogTimeTolerance_s) +
                       " s); to read the log in file order regardless of its stamps, ignore "
                       "them (--ignore-timestamps; LogReadOptions::ignore_timestamps)");
      }
      ++stats_.backward_timestamps;
      stats_.max_backward_step_s = std::max(stats_.max_backward_step_s, step);
    }
    clock.last_s = t;
  }

  // `ipc_timestamp hostname logger_timestamp` at `index`; `clock` (null for PARAM) checks the
  // stream. With ignore_timestamps the record is stamped with its place (log_io.hpp).
  MessageStamp StampAt(std::size_t index, StreamClock* clock) {
    MessageStamp stamp;
    stamp.ipc_timestamp_s = Timestamp(index, "ipc_timestamp");
    stamp.hostname = std::string(line_[index + 1]);
    stamp.logger_timestamp_s = Timestamp(index + 2, "logger_timestamp");
    if (clock != nullptr) Tick(stamp.ipc_timestamp_s, *clock);
    return ignore_timestamps_ ? Restamped(stamp) : stamp;
  }

  MessageStamp Restamped(const MessageStamp& stamp) const {
    MessageStamp index = IndexStamp(stats_.scans);
    index.hostname = stamp.hostname;
    return index;
  }

  // PARAM name value [ipc_timestamp] hostname logger_timestamp. Old logs (aces) omit the ipc
  // timestamp; then both stamps take the logger's. A value may hold spaces (joined by one).
  LogRecord ParseParam() {
    if (line_.size() < 3) {
      line_.Fail(line_.size() < 2 ? "name" : "value",
                 "line ends early: PARAM needs a name and a value");
    }
    ParamRecord param;
    param.name = std::string(line_[1]);
    std::size_t value_end = line_.size();
    double number = 0.0;
    const std::size_t n = line_.size();
    if (n >= 6 && ParseDouble(line_[n - 3], number) && ParseDouble(line_[n - 1], number)) {
      param.stamp = StampAt(n - 3, nullptr);
      value_end = n - 3;
    } else if (n >= 5 && !ParseDouble(line_[n - 2], number) && ParseDouble(line_[n - 1], number)) {
      param.stamp.hostname = std::string(line_[n - 2]);
      param.stamp.logger_timestamp_s = Timestamp(n - 1, "logger_timestamp");
      param.stamp.ipc_timestamp_s = param.stamp.logger_timestamp_s;
      if (ignore_timestamps_) param.stamp = Restamped(param.stamp);
      value_end = n - 2;
    }
    for (std::size_t i = 2; i < value_end; ++i) {
      if (i > 2) param.value += ' ';
      param.value += line_[i];
    }
    InterpretParam(param.name, param.value, value_end == 3);
    return param;
  }

  // The PARAMs the reader uses; `single` when the value is one token (a number can be).
  void InterpretParam(const std::string& name, const std::string& value, bool single) {
    if (name == kParamFrontLaserMaxRange) {
      front_laser_max_range_m_ = ParamValue(name, value, single, 0.0, kMaxLogRange_m, "m");
      if (front_laser_max_range_m_ == 0.0) line_.Fail(name, "0 is not a positive range in metres");
    } else if (name == kParamFrontLaserResolution) {
      const double deg = ParamValue(name, value, single, 0.0, kMaxLaserResolution_deg, "deg");
      if (deg == 0.0) line_.Fail(name, "0 is not a positive angle in degrees");
      front_laser_resolution_rad_ = deg * std::numbers::pi / 180.0;
    } else if (name == kParamFrontLaserOffset) {
      param_mounting_.x =
          ParamValue(name, value, single, -kMaxLaserOffset_m, kMaxLaserOffset_m, "m");
      param_mounting_seen_ = true;
    } else if (name == kParamFrontLaserSideOffset) {
      param_mounting_.y =
          ParamValue(name, value, single, -kMaxLaserOffset_m, kMaxLaserOffset_m, "m");
      param_mounting_seen_ = true;
    } else if (name == kParamFrontLaserAngularOffset) {
      param_mounting_.theta =
          ParamValue(name, value, single, -std::numbers::pi, std::numbers::pi, "rad");
      param_mounting_seen_ = true;
    }
  }

  double ParamValue(const std::string& name, const std::string& value, bool single, double lo,
                    double hi, const char* unit) const {
    double number = 0.0;
    if (!single || !ParseDouble(value, number) || !std::isfinite(number)) {
      line_.Fail(name, Quote(value) + " is not a number of " + unit);
    }
    if (number < lo || number > hi) {
      line_.Fail(name, Quote(value) + " is outside the allowed range [" + FormatDouble(lo) + ", " +
                           FormatDouble(hi) + "] " + unit);
    }
    return number;
  }

  LogRecord ParseOdom() {
    ExpectFields(
        {"x", "y", "theta", "tv", "rv", "accel", "ipc_timestamp", "hostname", "logger_timestamp"});
    OdometryReading odom;
    odom.odom_T_robot = line_.PoseAt(1, "x", "y", "theta");
    odom.translational_velocity_mps = line_.Finite(4, "tv");
    odom.rotational_velocity_radps = line_.Finite(5, "rv");
    odom.acceleration_mps2 = line_.Finite(6, "accel");
    odom.stamp = StampAt(7, &odom_clock_);
    return odom;
  }

  LogRecord ParseTruePos() {
    ExpectFields({"true_x", "true_y", "true_theta", "odom_x", "odom_y", "odom_theta",
                  "ipc_timestamp", "hostname", "logger_timestamp"});
    TruePoseReading truth;
    truth.world_T_robot = line_.PoseAt(1, "true_x", "true_y", "true_theta");
    truth.odom_T_robot = line_.PoseAt(4, "odom_x", "odom_y", "odom_theta");
    truth.stamp = StampAt(7, &truth_clock_);
    return truth;
  }

  // The mounting of the scan (log_io.hpp): PARAM, else the laser pose, else the pivot.
  void SetMounting(LaserScan& scan) const {
    if (param_mounting_seen_) {
      scan.robot_T_laser = param_mounting_;
      scan.mounting = MountingSource::kParam;
    } else if (laser_pose_mounting_) {
      scan.robot_T_laser = *laser_pose_mounting_;
      scan.mounting = MountingSource::kLaserPose;
    } else {
      scan.robot_T_laser = Pose2{};
      scan.mounting = MountingSource::kDefaultPivot;
    }
  }

  // Pose triples (named `names`: laser x, y, theta, robot x, y, theta), mounting and stamp of
  // a laser line whose laser triple starts at `tail_pose`.
  void FinishScan(LaserScan& scan, std::size_t tail_pose, std::size_t stamp_index,
                  const char* const (&names)[6]) {
    scan.logged_laser_pose = line_.PoseAt(tail_pose, names[0], names[1], names[2]);
    scan.odom_T_robot = line_.PoseAt(tail_pose + 3, names[3], names[4], names[5]);
    scan.has_odometry = true;
    SetMounting(scan);
    scan.has_timestamp = !ignore_timestamps_;
    scan.stamp = StampAt(stamp_index, &laser_clock_);
    CountScan(scan, stats_);
  }

  // FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
  LogRecord ParseFlaser() {
    if (line_.size() < 2) line_.Fail("num_readings", "line ends early: FLASER needs num_readings");
    const std::size_t n = line_.BeamCountAt(1, "num_readings");
    line_.ExpectFields("num_readings", std::to_string(n) + " readings", n + 11);
    LaserScan scan;
    scan.kind = LaserMessageKind::kFlaser;
    line_.RangesAt(2, n, scan.ranges_m, "range");
    SetHalfCircleBeams(scan);
    // A stated resolution that disagrees with the 180-degree rule wins; the beams are then
    // centred on the heading.
    if (front_laser_resolution_rad_ && n > 1 &&
        std::abs(*front_laser_resolution_rad_ - scan.angle_increment_rad) > 1e-6) {
      if (static_cast<double>(n - 1) * *front_laser_resolution_rad_ > 2.0 * std::numbers::pi) {
        line_.Fail("num_readings", std::to_string(n) + " readings at the stated " +
                                       kParamFrontLaserResolution + " span more than 360 deg");
      }
      scan.angle_increment_rad = *front_laser_resolution_rad_;
      scan.start_angle_rad = -0.5 * static_cast<double>(n - 1) * scan.angle_increment_rad;
    }
    scan.max_range_m = front_laser_max_range_m_;
    static const char* const kPoseNames[] = {"x", "y", "theta", "odom_x", "odom_y", "odom_theta"};
    FinishScan(scan, n + 2, n + 8, kPoseNames);
    return scan;
  }

  // ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
  //   n r1..rn n_remissions rem.. laser_x laser_y laser_theta robot_x robot_y robot_theta
  //   tv rv forward_safety_dist side_safety_dist turn_axis ipc_timestamp hostname logger_timestamp
  LogRecord ParseRobotLaser1() {
    if (line_.size() < 9) {
      static const char* const kNames[] = {"laser_type",     "start_angle", "fov",
                                           "angular_res",    "max_range",   "accuracy",
                                           "remission_mode", "num_readings"};
      line_.Fail(kNames[line_.size() - 1],
                 "line ends early: ROBOTLASER1 needs at least 26 fields, found " +
                     std::to_string(line_.size()));
    }
    constexpr double kTurn = 2.0 * std::numbers::pi;
    LaserScan scan;
    scan.kind = LaserMessageKind::kRobotLaser1;
    if (!ParseInt(line_[1], scan.laser_type)) {
      line_.Fail("laser_type", Quote(line_[1]) + " is not an integer");
    }
    scan.start_angle_rad = line_.Within(2, "start_angle", -kTurn, kTurn, "rad");
    scan.fov_rad = line_.Within(3, "fov", -kTurn, kTurn, "rad");
    scan.angle_increment_rad = line_.Within(4, "angular_res", -kTurn, kTurn, "rad");
    scan.max_range_m = line_.Within(5, "max_range", 0.0, kMaxLogRange_m, "m");
    if (!(scan.max_range_m > 0.0)) line_.Fail("max_range", "must be a positive number of metres");
    scan.accuracy_m = line_.Finite(6, "accuracy");
    if (!ParseInt(line_[7], scan.remission_mode)) {
      line_.Fail("remission_mode", Quote(line_[7]) + " is not an integer");
    }
    const std::size_t n = line_.BeamCountAt(8, "num_readings");
    if (n > 1 && static_cast<double>(n - 1) * std::abs(scan.angle_increment_rad) > kTurn + 1e-6) {
      line_.Fail("angular_res", std::to_string(n) + " readings " +
                                    FormatDouble(scan.angle_increment_rad) +
                                    " rad apart span more than a full turn");
    }
    // Without remissions the line needs n + 24 fields; n_remissions sits at 9 + n.
    if (line_.size() < n + 24) {
      line_.Fail("num_readings", "ROBOTLASER1 says " + std::to_string(n) +
                                     " readings, so the line needs at least " +
                                     std::to_string(n + 24) + " fields, but it has " +
                                     std::to_string(line_.size()) +
                                     " (the count disagrees with the numbers, or the line is "
                                     "truncated)");
    }
    line_.RangesAt(9, n, scan.ranges_m, "range");
    const std::size_t m = line_.BeamCountAt(9 + n, "num_remissions");
    line_.ExpectFields("num_remissions",
                       std::to_string(n) + " readings and " + std::to_string(m) + " remissions",
                       n + m + 24);
    line_.RangesAt(10 + n, m, scan.remissions, "remission");
    const std::size_t tail = 10 + n + m;
    scan.translational_velocity_mps = line_.Finite(tail + 6, "tv");
    scan.rotational_velocity_radps = line_.Finite(tail + 7, "rv");
    scan.forward_safety_dist_m = line_.Finite(tail + 8, "forward_safety_dist");
    scan.side_safety_dist_m = line_.Finite(tail + 9, "side_safety_dist");
    scan.turn_axis = line_.Finite(tail + 10, "turn_axis");
    static const char* const kPoseNames[] = {"laser_x", "laser_y", "laser_theta",
                                             "robot_x", "robot_y", "robot_theta"};
    FinishScan(scan, tail, tail + 11, kPoseNames);
    return scan;
  }

  bool ignore_timestamps_;
  std::optional<Pose2> laser_pose_mounting_;
  double front_laser_max_range_m_ = kDefaultFlaserMaxRange_m;
  // The mounting the PARAMs state (forward, side and angular offset) and whether any was read.
  Pose2 param_mounting_;
  bool param_mounting_seen_ = false;
  std::optional<double> front_laser_resolution_rad_;
  StreamClock laser_clock_;
  StreamClock odom_clock_;
  StreamClock truth_clock_;
};

}  // namespace

std::unique_ptr<LogReader> MakeCarmenReader(const std::filesystem::path& path,
                                            const LogReadOptions& options) {
  return std::make_unique<CarmenReader>(path, options);
}

}  // namespace dpslam::detail
