#pragma once
// The sensor-data contract: what a log holds, what `sim/` writes and what the filter reads.

#include <cmath>
#include <cstddef>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "dpslam/pose.hpp"

namespace dpslam {

// The three fields that end every CARMEN line: `ipc_timestamp ipc_hostname logger_timestamp`.
struct MessageStamp {
  double ipc_timestamp_s = 0.0;     // seconds (epoch or since start, as the log has it)
  std::string hostname = "dpslam";  // a single token
  double logger_timestamp_s = 0.0;  // seconds
  bool operator==(const MessageStamp&) const = default;
};

// `PARAM name value`.
struct ParamRecord {
  std::string name;
  std::string value;
  MessageStamp stamp;
  bool operator==(const ParamRecord&) const = default;
};

// `ODOM x y theta tv rv accel`: the pose integrated from wheel odometry.
struct OdometryReading {
  Pose2 odom_T_robot;              // metres, radians, in the odometry frame
  double translational_velocity_mps = 0.0;
  double rotational_velocity_radps = 0.0;
  double acceleration_mps2 = 0.0;
  MessageStamp stamp;
  bool operator==(const OdometryReading&) const = default;
};

// `TRUEPOS true_x true_y true_theta odom_x odom_y odom_theta`: ground truth from a simulator.
struct TruePoseReading {
  Pose2 world_T_robot;  // the true pose
  Pose2 odom_T_robot;   // the odometry pose at the same time
  MessageStamp stamp;
  bool operator==(const TruePoseReading&) const = default;
};

// Which line type a scan came from (so that a writer can reproduce it).
enum class LaserMessageKind { kFlaser, kRobotLaser1, kNative };

// Where a scan's robot_T_laser comes from (log_io.hpp states the readers' rule).
enum class MountingSource {
  kNativeDefault,  // the log states nothing (DP-SLAM native, scans built in code): the
                   // filter's configured mounting applies
  kParam,          // CARMEN `PARAM robot_frontlaser_offset`
  kLaserPose,      // CARMEN: the laser pose against the robot pose of the laser lines
  kDefaultPivot,   // CARMEN stating neither: the laser at the pivot
};

// "native_default", "param", "laser_pose", "default_pivot".
inline const char* MountingSourceName(MountingSource source) {
  switch (source) {
    case MountingSource::kNativeDefault: return "native_default";
    case MountingSource::kParam: return "param";
    case MountingSource::kLaserPose: return "laser_pose";
    case MountingSource::kDefaultPivot: return "default_pivot";
  }
  return "native_default";
}

// One sweep of a planar laser range finder.
//
// Beam i points at start_angle_rad + i * angle_increment_rad in the laser's frame (0 = ahead,
// counter-clockwise positive). Ranges are kept exactly as read: a reading is "no return" when it
// is NaN, infinite, zero or negative, or at or beyond max_range_m (see IsNoReturn).
struct LaserScan {
  std::vector<double> ranges_m;
  double start_angle_rad = -std::numbers::pi / 2.0;
  double angle_increment_rad = std::numbers::pi / 180.0;
  double max_range_m = 81.91;
  Pose2 robot_T_laser;        // mounting offset of the laser on the robot
  // Where robot_T_laser comes from; kNativeDefault: nowhere (robot_T_laser is the identity
  // and means nothing).
  MountingSource mounting = MountingSource::kNativeDefault;
  Pose2 odom_T_robot;         // odometry pose of the robot when the scan was taken
  bool has_odometry = false;  // false when the log gives no odometry for this scan
  // The pose triple a CARMEN FLASER/ROBOTLASER1 line carries before the odometry triple (the
  // laser's pose as estimated by whoever wrote the log; equal to odometry in raw logs).
  Pose2 logged_laser_pose;
  bool has_timestamp = true;  // false for logs without timestamps (stamp holds the scan index)
  MessageStamp stamp;
  LaserMessageKind kind = LaserMessageKind::kFlaser;

  // ROBOTLASER1 fields, kept for an exact round trip; unused for FLASER and native scans.
  int laser_type = 0;
  double fov_rad = 0.0;  // the field of view the line states
  double accuracy_m = 0.0;
  int remission_mode = 0;
  std::vector<double> remissions;
  double translational_velocity_mps = 0.0;
  double rotational_velocity_radps = 0.0;
  double forward_safety_dist_m = 0.0;
  double side_safety_dist_m = 0.0;
  double turn_axis = 0.0;

  std::size_t size() const { return ranges_m.size(); }
  bool StatesMounting() const { return mounting != MountingSource::kNativeDefault; }
  double BeamAngle(std::size_t i) const {
    return start_angle_rad + static_cast<double>(i) * angle_increment_rad;
  }
  bool IsNoReturn(std::size_t i) const {
    const double r = ranges_m[i];
    return !std::isfinite(r) || r <= 0.0 || r >= max_range_m;
  }
  std::size_t CountNoReturn() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < ranges_m.size(); ++i) n += IsNoReturn(i) ? 1 : 0;
    return n;
  }
  bool operator==(const LaserScan&) const = default;
};

using LogRecord = std::variant<ParamRecord, OdometryReading, LaserScan, TruePoseReading>;

}  // namespace dpslam
