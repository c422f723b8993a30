#pragma once
// Streaming log readers and the CARMEN writer (DESIGN.md section 3).
//
// A reader holds one line at a time, so a multi-gigabyte log never sits in memory whole.
// Malformed input throws dpslam::InputError naming the file, the 1-based line and the field.
//
// Conventions (DESIGN.md section 3, and what this reader chose where the format is silent):
// - Files may be gzipped (recognised by the magic bytes 1f 8b, not the name). Lines starting
//   with `#` are comments; blank lines are allowed. Numbers are read locale-independently;
//   "nan", "inf", "-inf" are numbers.
// - CARMEN: PARAM, ODOM, FLASER, ROBOTLASER1 and TRUEPOS are read; every other message type
//   (NEFF, SYNC, RLASER, ...) is skipped and counted in LogReadStats::skipped_counts.
//   A PARAM line may lack its ipc timestamp (`PARAM name value host logger_ts`, as in old logs):
//   then both stamps take the logger timestamp.
// - FLASER lines do not hold the beam geometry: beams are centred on the heading over 180 deg,
//   start_angle = -pi/2, increment = pi/n for even n (180 beams: -90..+89 deg, as CARMEN) and
//   pi/(n-1) for odd n (181 beams: -90..+90 deg); n = 1 is one beam straight ahead, n = 0 an
//   empty scan. If a `PARAM laser_front_laser_resolution` (degrees) states another increment,
//   that increment is used and the beams are centred on the heading instead. max_range_m is the
//   value of the last `PARAM robot_front_laser_max` before the scan, else kDefaultFlaserMaxRange_m
//   (81.91 m, the SICK's "no return" value). The first pose triple goes to
//   LaserScan::logged_laser_pose, the odometry triple to odom_T_robot (has_odometry = true).
//   Laser mounting (LaserScan::robot_T_laser and ::mounting, in this order): the last
//   `PARAM robot_frontlaser_offset` before the scan (metres ahead of the pivot along x), with
//   the last `robot_frontlaser_side_offset` (metres to the left, y) and
//   `robot_frontlaser_angular_offset` (radians, counter-clockwise) before it, 0 when absent
//   (MountingSource::kParam; a side or angular offset alone also counts as the PARAM mounting,
//   the forward offset 0); else, when the laser pose of the laser lines differs from their
//   robot pose meaningfully (by more than kMountingMinOffset_m or kMountingMinYaw_rad) and
//   consistently (the first kMountingProbeScans laser lines all agree with the first within
//   kMountingTolerance_m / _rad), that difference in the robot frame, inv(robot) * laser
//   (kLaserPose); else the laser at the pivot (kDefaultPivot). Corrected logs, whose laser
//   pose is a SLAM result and the robot pose raw odometry, disagree from line to line and so
//   get the pivot. ROBOTLASER1 scans follow the same rule.
// - ROBOTLASER1: every field of the line is kept in LaserScan (laser triple -> logged_laser_pose,
//   robot triple -> odom_T_robot), so that CarmenWriter reproduces it exactly.
// - Timestamps are kept as read (epoch or relative). Within one stream (laser: FLASER and
//   ROBOTLASER1; ODOM; TRUEPOS) an ipc timestamp earlier than the previous one by more than
//   kLogTimeTolerance_s (1 s) is an error (field ipc_timestamp) that names the way out,
//   LogReadOptions::ignore_timestamps; smaller jitter is accepted. An ipc timestamp of exactly
//   0 means "not stamped" and is exempt from that check (the aces log follows every FLASER
//   with an ODOM stamped 0). With ignore_timestamps, records are taken in file order and
//   restamped as native ones are (both timestamps = the index of the scan the record is or
//   precedes; scans have has_timestamp = false); the zero and backward stamps are counted in
//   LogReadStats instead.
// - DP-SLAM native: `Odometry x y theta` sets the odometry of the `Laser n r1..rn` lines that
//   follow (a Laser before any Odometry has has_odometry = false); beams as FLASER (181 beams:
//   -90..+90 deg, increment pi/180); max_range_m = kNativeMaxRange_m (8.18 m), so that the
//   log's "no return" readings of 8.183..8.191 m count as no return. There are no timestamps:
//   scans have has_timestamp = false and stamp.ipc_timestamp_s = logger_timestamp_s = scan
//   index (0, 1, ...); an Odometry record carries the index of the scan that follows it.
//   Any other keyword is an error.
// - No-return readings (NaN, inf, <= 0, >= max range; LaserScan::IsNoReturn) are kept as read
//   and counted, never dropped and never an error. The beam count may change within a log;
//   0 beams is a valid (empty) scan.
// - Limits (a value outside is an error naming file, line, field and the allowed range):
//   pose coordinates |x|, |y| <= kMaxLogCoordinate_m (1e7 m), headings |theta| <=
//   kMaxLogAngle_rad (1e6 rad, unwrapped odometry allowed); ipc and logger timestamps in
//   [0, kMaxLogTimestamp_s] (1e10 s, the year 2286 as epoch seconds); at most kMaxLogBeams
//   (100000) readings per scan and lines of at most 4 MiB; max ranges (PARAM
//   robot_front_laser_max, ROBOTLASER1 max_range) in (0, kMaxLogRange_m] (1000 m); the laser
//   offsets |robot_frontlaser_offset|, |robot_frontlaser_side_offset| <= kMaxLaserOffset_m
//   (10 m), |robot_frontlaser_angular_offset| <= pi; a stated FLASER resolution
//   in (0, 45] deg and ROBOTLASER1 angles within [-2 pi, 2 pi], the beams spanning at most a
//   full turn. Fields that nothing computes with (velocities, accelerations, accuracy,
//   safety distances, turn axis) must be finite.

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "dpslam/sensor_data.hpp"

namespace dpslam {

// Default FLASER max range when no `PARAM robot_front_laser_max` precedes a scan, metres.
inline constexpr double kDefaultFlaserMaxRange_m = 81.91;
// Max range given to DP-SLAM native scans, metres (readings at or beyond are no return).
inline constexpr double kNativeMaxRange_m = 8.18;
// How far an ipc timestamp may go back within one message stream before it is an error, seconds.
inline constexpr double kLogTimeTolerance_s = 1.0;
// Limits of the readers (see the list above).
inline constexpr double kMaxLogCoordinate_m = 1e7;
inline constexpr double kMaxLogAngle_rad = 1e6;
inline constexpr double kMaxLogTimestamp_s = 1e10;
inline constexpr std::size_t kMaxLogBeams = 100000;
inline constexpr double kMaxLogRange_m = 1000.0;
inline constexpr double kMaxLaserOffset_m = 10.0;
inline constexpr double kMaxLaserResolution_deg = 45.0;
// The laser-pose mounting rule (see above).
inline constexpr double kMountingMinOffset_m = 0.005;
inline constexpr double kMountingMinYaw_rad = 0.005;
inline constexpr double kMountingTolerance_m = 0.01;
inline constexpr double kMountingTolerance_rad = 0.01;
inline constexpr std::size_t kMountingProbeScans = 100;
// PARAM names the CARMEN reader interprets (the simulator writes the first three).
inline constexpr const char* kParamFrontLaserMaxRange = "robot_front_laser_max";  // metres
inline constexpr const char* kParamFrontLaserOffset = "robot_frontlaser_offset";  // metres, +x
inline constexpr const char* kParamFrontLaserSideOffset = "robot_frontlaser_side_offset";  // m, +y
inline constexpr const char* kParamFrontLaserAngularOffset =
    "robot_frontlaser_angular_offset";  // radians, counter-clockwise
inline constexpr const char* kParamFrontLaserResolution = "laser_front_laser_resolution";  // deg

enum class LogFormat {
  kAuto,    // decide from the content (see DetectLogFormat)
  kCarmen,  // CARMEN text log (.clf, .log), possibly gzipped
  kNative,  // DP-SLAM's own `Odometry` / `Laser` line pairs
};

// What a reader has seen so far; complete once Next() has returned nullopt.
struct LogReadStats {
  std::map<std::string, std::size_t> message_counts;  // every message keyword, read or skipped
  std::map<std::string, std::size_t> skipped_counts;  // keywords the reader does not interpret
  std::size_t comment_lines = 0;
  std::size_t blank_lines = 0;
  std::size_t scans = 0;
  std::size_t readings = 0;            // beams over all scans
  std::size_t no_return_readings = 0;  // NaN, inf, <= 0 or >= max range (kept, not dropped)
  std::size_t lines = 0;               // lines read
  // Time stamps (CARMEN): ipc stamps of exactly 0 ("not stamped"), and, read with
  // LogReadOptions::ignore_timestamps, the stamps that went back by more than
  // kLogTimeTolerance_s within their stream and the largest such step.
  std::size_t zero_timestamps = 0;
  std::size_t backward_timestamps = 0;
  double max_backward_step_s = 0.0;
};

// How to read a log.
struct LogReadOptions {
  LogFormat format = LogFormat::kAuto;
  // Take the records in file order and ignore their time stamps (published logs whose stamps
  // are zero, garbage or go backwards; see the timestamp rule above).
  bool ignore_timestamps = false;
};

class LogReader {
 public:
  virtual ~LogReader() = default;
  // The next record in file order, or nullopt at the end. Throws InputError on a malformed line.
  virtual std::optional<LogRecord> Next() = 0;
  virtual const LogReadStats& stats() const = 0;
  virtual LogFormat format() const = 0;
  virtual const std::filesystem::path& path() const = 0;
  // The 1-based line of the record Next() returned last (0 before the first).
  virtual int line_number() const = 0;
};

// "auto", "carmen" or "dpslam-native".
const char* LogFormatName(LogFormat format);

// Looks at the first lines of `path` (gunzipped if needed) and says which format it holds.
// Throws InputError for a missing, empty or unrecognisable file.
LogFormat DetectLogFormat(const std::filesystem::path& path);

// Opens a log for streaming. Throws InputError if the file is missing or not a log.
std::unique_ptr<LogReader> OpenLog(const std::filesystem::path& path,
                                   LogFormat format = LogFormat::kAuto);
std::unique_ptr<LogReader> OpenLog(const std::filesystem::path& path,
                                   const LogReadOptions& options);

// Reads records until the next laser scan; nullopt at the end of the log. Scans carry their
// odometry (from the FLASER/ROBOTLASER1 line itself, or the preceding `Odometry` line).
std::optional<LaserScan> NextScan(LogReader& reader);

// Writes CARMEN lines in the C locale with enough digits that the reader gets the same doubles
// back. Scans are written as FLASER or ROBOTLASER1 according to their `kind` (native scans as
// FLASER). A FLASER line holds neither beam angles, max range nor robot_T_laser: the reader
// derives them (see above), so write the PARAMs robot_front_laser_max / robot_frontlaser_offset
// first where they differ from the defaults. A scan without odometry is written with its
// odom_T_robot (read back with has_odometry = true). Throws std::invalid_argument for a hostname
// or PARAM name that is empty or holds white space, or an empty PARAM value.
class CarmenWriter {
 public:
  explicit CarmenWriter(std::ostream& out);
  void Write(const LogRecord& record);
  void WriteComment(const std::string& text);  // "# text"

 private:
  std::ostream& out_;
};

}  // namespace dpslam
