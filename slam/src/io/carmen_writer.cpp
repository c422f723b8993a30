// The CARMEN writer: C locale, shortest round-trip numbers (DESIGN.md section 3).

#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include "dpslam/io/log_io.hpp"
#include "number_parsing.hpp"

namespace dpslam {
namespace {

using detail::AppendNumber;

void CheckToken(const std::string& token, const char* field) {
  if (token.empty()) throw std::invalid_argument(std::string("CarmenWriter: empty ") + field);
  for (char c : token) {
    if (detail::IsSpace(c) || c == '\n') {
      throw std::invalid_argument(std::string("CarmenWriter: ") + field + " '" + token +
                                  "' holds white space");
    }
  }
}

void AppendPose(std::string& line, const Pose2& pose) {
  AppendNumber(line, pose.x);
  AppendNumber(line, pose.y);
  AppendNumber(line, pose.theta);
}

void AppendStamp(std::string& line, const MessageStamp& stamp) {
  CheckToken(stamp.hostname, "hostname");
  AppendNumber(line, stamp.ipc_timestamp_s);
  line += ' ';
  line += stamp.hostname;
  AppendNumber(line, stamp.logger_timestamp_s);
}

void AppendScan(std::string& line, const LaserScan& scan) {
  if (scan.kind == LaserMessageKind::kRobotLaser1) {
    line += "ROBOTLASER1 ";
    line += std::to_string(scan.laser_type);
    AppendNumber(line, scan.start_angle_rad);
    AppendNumber(line, scan.fov_rad);
    AppendNumber(line, scan.angle_increment_rad);
    AppendNumber(line, scan.max_range_m);
    AppendNumber(line, scan.accuracy_m);
    line += ' ';
    line += std::to_string(scan.remission_mode);
    line += ' ';
    line += std::to_string(scan.ranges_m.size());
    for (double r : scan.ranges_m) AppendNumber(line, r);
    line += ' ';
    line += std::to_string(scan.remissions.size());
    for (double r : scan.remissions) AppendNumber(line, r);
    AppendPose(line, scan.logged_laser_pose);
    AppendPose(line, scan.odom_T_robot);
    AppendNumber(line, scan.translational_velocity_mps);
    AppendNumber(line, scan.rotational_velocity_radps);
    AppendNumber(line, scan.forward_safety_dist_m);
    AppendNumber(line, scan.side_safety_dist_m);
    AppendNumber(line, scan.turn_axis);
  } else {
    line += "FLASER ";
    line += std::to_string(scan.ranges_m.size());
    for (double r : scan.ranges_m) AppendNumber(line, r);
    AppendPose(line, scan.logged_laser_pose);
    AppendPose(line, scan.odom_T_robot);
  }
  AppendStamp(line, scan.stamp);
}

}  // namespace

CarmenWriter::CarmenWriter(std::ostream& out) : out_(out) {}

void CarmenWriter::Write(const LogRecord& record) {
  std::string line;
  line.reserve(256);
  std::visit(
      [&line](const auto& r) {
        using T = std::decay_t<decltype(r)>;
        if constexpr (std::is_same_v<T, ParamRecord>) {
          CheckToken(r.name, "PARAM name");
          if (r.value.empty() || r.value.find_first_of("\n\r") != std::string::npos ||
              detail::IsSpace(r.value.front()) || detail::IsSpace(r.value.back())) {
            throw std::invalid_argument("CarmenWriter: PARAM value '" + r.value +
                                        "' is empty, holds a line break or starts/ends with space");
          }
          line += "PARAM ";
          line += r.name;
          line += ' ';
          line += r.value;
          AppendStamp(line, r.stamp);
        } else if constexpr (std::is_same_v<T, OdometryReading>) {
          line += "ODOM";
          AppendPose(line, r.odom_T_robot);
          AppendNumber(line, r.translational_velocity_mps);
          AppendNumber(line, r.rotational_velocity_radps);
          AppendNumber(line, r.acceleration_mps2);
          AppendStamp(line, r.stamp);
        } else if constexpr (std::is_same_v<T, TruePoseReading>) {
          line += "TRUEPOS";
          AppendPose(line, r.world_T_robot);
          AppendPose(line, r.odom_T_robot);
          AppendStamp(line, r.stamp);
        } else {
          AppendScan(line, r);
        }
      },
      record);
  line += '\n';
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
}

void CarmenWriter::WriteComment(const std::string& text) {
  std::string line = "# ";
  for (char c : text) {
    line += c;
    if (c == '\n') line += "# ";
  }
  line += '\n';
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
}

}  // namespace dpslam
