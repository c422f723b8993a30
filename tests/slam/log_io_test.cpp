// Log readers and the CARMEN writer (DESIGN.md section 3): round trips, the FLASER beam
// geometry, skipped messages, gzip, no-return readings, the native format, the real logs.

#include "dpslam/io/log_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dpslam/error.hpp"

namespace dpslam {
namespace {

namespace fs = std::filesystem;

// Bit-equal, except that any NaN equals any NaN.
bool SameDouble(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool SamePose(const Pose2& a, const Pose2& b) {
  return SameDouble(a.x, b.x) && SameDouble(a.y, b.y) && SameDouble(a.theta, b.theta);
}

bool SameStamp(const MessageStamp& a, const MessageStamp& b) {
  return SameDouble(a.ipc_timestamp_s, b.ipc_timestamp_s) && a.hostname == b.hostname &&
         SameDouble(a.logger_timestamp_s, b.logger_timestamp_s);
}

bool SameVector(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameDouble(a[i], b[i])) return false;
  }
  return true;
}

bool SameScan(const LaserScan& a, const LaserScan& b) {
  return SameVector(a.ranges_m, b.ranges_m) && SameDouble(a.start_angle_rad, b.start_angle_rad) &&
         SameDouble(a.angle_increment_rad, b.angle_increment_rad) &&
         SameDouble(a.max_range_m, b.max_range_m) && SamePose(a.robot_T_laser, b.robot_T_laser) &&
         SamePose(a.odom_T_robot, b.odom_T_robot) && a.has_odometry == b.has_odometry &&
         SamePose(a.logged_laser_pose, b.logged_laser_pose) && a.has_timestamp == b.has_timestamp &&
         SameStamp(a.stamp, b.stamp) && a.kind == b.kind && a.mounting == b.mounting &&
         a.laser_type == b.laser_type &&
         SameDouble(a.fov_rad, b.fov_rad) && SameDouble(a.accuracy_m, b.accuracy_m) &&
         a.remission_mode == b.remission_mode && SameVector(a.remissions, b.remissions) &&
         SameDouble(a.translational_velocity_mps, b.translational_velocity_mps) &&
         SameDouble(a.rotational_velocity_radps, b.rotational_velocity_radps) &&
         SameDouble(a.forward_safety_dist_m, b.forward_safety_dist_m) &&
         SameDouble(a.side_safety_dist_m, b.side_safety_dist_m) &&
         SameDouble(a.turn_axis, b.turn_axis);
}

bool SameRecord(const LogRecord& a, const LogRecord& b) {
  if (a.index() != b.index()) return false;
  if (const auto* p = std::get_if<ParamRecord>(&a)) {
    const auto& q = std::get<ParamRecord>(b);
    return p->name == q.name && p->value == q.value && SameStamp(p->stamp, q.stamp);
  }
  if (const auto* p = std::get_if<OdometryReading>(&a)) {
    const auto& q = std::get<OdometryReading>(b);
    return SamePose(p->odom_T_robot, q.odom_T_robot) &&
           SameDouble(p->translational_velocity_mps, q.translational_velocity_mps) &&
           SameDouble(p->rotational_velocity_radps, q.rotational_velocity_radps) &&
           SameDouble(p->acceleration_mps2, q.acceleration_mps2) && SameStamp(p->stamp, q.stamp);
  }
  if (const auto* p = std::get_if<TruePoseReading>(&a)) {
    const auto& q = std::get<TruePoseReading>(b);
    return SamePose(p->world_T_robot, q.world_T_robot) &&
           SamePose(p->odom_T_robot, q.odom_T_robot) && SameStamp(p->stamp, q.stamp);
  }
  return SameScan(std::get<LaserScan>(a), std::get<LaserScan>(b));
}

// Our own uniform sampler on a fixed engine, so that the records do not depend on the library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  std::size_t Index(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }
  // A double of awkward magnitude now and then, to exercise the shortest representation.
  double Any() {
    switch (Index(8)) {
      case 0:
        return 0.0;
      case 1:
        return -0.0;
      case 2:
        return Uniform(-1.0, 1.0) * 1e-300;
      case 3:
        return Uniform(-1.0, 1.0) * 1e300;
      default:
        return Uniform(-500.0, 500.0);
    }
  }
  // Like Any, within the readers' coordinate limit (log_io.hpp).
  double Coordinate() {
    const double v = Any();
    return std::abs(v) > 1e6 ? v * 1e-294 : v;  // the 1e300 case at 1e6
  }
  double Range(double max_range_m) {
    switch (Index(20)) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return 0.0;
      case 3:
        return -1.0;
      case 4:
        return max_range_m;
      default:
        return Uniform(0.0, 1.2 * max_range_m);
    }
  }

 private:
  std::mt19937_64 engine_;
};

class LogIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("dpslam_log_io_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  fs::path dir_;
};

std::vector<LogRecord> ReadAll(const fs::path& path, LogFormat format = LogFormat::kAuto) {
  auto reader = OpenLog(path, format);
  std::vector<LogRecord> records;
  while (auto record = reader->Next()) records.push_back(std::move(*record));
  return records;
}

// Random records that a CARMEN file can hold exactly: FLASER geometry and robot_T_laser follow
// the PARAMs written before them (the first record states the laser offset).
std::vector<LogRecord> RandomRecords(std::uint64_t seed, std::size_t count) {
  Random random(seed);
  std::vector<LogRecord> records;
  double max_range_m = kDefaultFlaserMaxRange_m;
  double offset_m = 0.0;
  double time_s = random.Uniform(0.0, 2e9);
  const std::vector<std::string> hosts = {"sim", "pippo", "host-1.local"};
  auto stamp = [&] {
    time_s += random.Uniform(0.0, 0.2);
    return MessageStamp{time_s, hosts[random.Index(hosts.size())], time_s + random.Uniform()};
  };
  auto pose = [&] {
    return Pose2{random.Coordinate(), random.Coordinate(), random.Uniform(-4.0, 4.0)};
  };
  records.push_back(ParamRecord{kParamFrontLaserOffset, "0", stamp()});
  for (std::size_t k = 0; k < count; ++k) {
    switch (random.Index(6)) {
      case 0: {
        ParamRecord param;
        if (random.Index(2) == 0) {
          max_range_m = random.Uniform(1.0, 100.0);
          param = {kParamFrontLaserMaxRange, "", stamp()};
          param.value = std::to_string(max_range_m);
          max_range_m = std::stod(param.value);
        } else if (random.Index(2) == 0) {
          param = {kParamFrontLaserOffset, "", stamp()};
          param.value = std::to_string(random.Uniform(-0.5, 0.5));
          offset_m = std::stod(param.value);
        } else {
          param = {"robot_use_laser", "on", stamp()};
        }
        records.push_back(param);
        break;
      }
      case 1:
        records.push_back(
            OdometryReading{pose(), random.Any(), random.Any(), random.Any(), stamp()});
        break;
      case 2:
        records.push_back(TruePoseReading{pose(), pose(), stamp()});
        break;
      case 3:
      case 4: {
        LaserScan scan;
        scan.kind = LaserMessageKind::kFlaser;
        const std::size_t sizes[] = {0, 1, 5, 180, 181, 360, 361};
        scan.ranges_m.resize(sizes[random.Index(7)]);
        for (double& r : scan.ranges_m) r = random.Range(max_range_m);
        const std::size_t n = scan.ranges_m.size();
        scan.start_angle_rad = n == 1 ? 0.0 : -std::numbers::pi / 2.0;
        scan.angle_increment_rad = n == 0       ? std::numbers::pi / 180.0
                                   : n == 1     ? 0.0
                                   : n % 2 == 0 ? std::numbers::pi / static_cast<double>(n)
                                                : std::numbers::pi / static_cast<double>(n - 1);
        scan.max_range_m = max_range_m;
        scan.robot_T_laser = {offset_m, 0.0, 0.0};
        scan.mounting = MountingSource::kParam;
        scan.logged_laser_pose = pose();
        scan.odom_T_robot = pose();
        scan.has_odometry = true;
        scan.stamp = stamp();
        records.push_back(scan);
        break;
      }
      default: {
        LaserScan scan;
        scan.kind = LaserMessageKind::kRobotLaser1;
        scan.laser_type = static_cast<int>(random.Index(5));
        scan.ranges_m.resize(random.Index(400));
        scan.max_range_m = random.Uniform(1.0, 80.0);
        for (double& r : scan.ranges_m) r = random.Range(scan.max_range_m);
        scan.remissions.resize(random.Index(2) == 0 ? 0 : scan.ranges_m.size());
        for (double& r : scan.remissions) r = random.Uniform();
        scan.start_angle_rad = random.Uniform(-3.0, 0.0);
        scan.fov_rad = random.Uniform(0.0, 6.0);
        scan.angle_increment_rad = random.Uniform(0.001, 0.015);  // 400 beams within a turn
        scan.accuracy_m = random.Uniform(0.0, 0.1);
        scan.remission_mode = static_cast<int>(random.Index(3));
        scan.robot_T_laser = {offset_m, 0.0, 0.0};
        scan.mounting = MountingSource::kParam;
        scan.logged_laser_pose = pose();
        scan.odom_T_robot = pose();
        scan.has_odometry = true;
        scan.translational_velocity_mps = random.Any();
        scan.rotational_velocity_radps = random.Any();
        scan.forward_safety_dist_m = random.Any();
        scan.side_safety_dist_m = random.Any();
        scan.turn_axis = random.Any();
        scan.stamp = stamp();
        records.push_back(scan);
      }
    }
  }
  return records;
}

std::string WriteCarmen(const std::vector<LogRecord>& records) {
  std::ostringstream text;
  CarmenWriter writer(text);
  writer.WriteComment("round trip\nsecond comment line");
  for (const LogRecord& record : records) writer.Write(record);
  return text.str();
}

TEST_F(LogIo, CarmenRoundTripIsBitExact) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const std::vector<LogRecord> records = RandomRecords(seed, 300);
    const fs::path path = Write("round_trip.clf", WriteCarmen(records));
    const std::vector<LogRecord> read = ReadAll(path);
    ASSERT_EQ(read.size(), records.size()) << "seed " << seed;
    for (std::size_t i = 0; i < records.size(); ++i) {
      ASSERT_TRUE(SameRecord(records[i], read[i])) << "seed " << seed << " record " << i;
    }
  }
}

TEST_F(LogIo, CarmenRoundTripCountsNoReturnReadings) {
  const std::vector<LogRecord> records = RandomRecords(11, 200);
  std::size_t scans = 0, readings = 0, no_return = 0;
  for (const LogRecord& record : records) {
    if (const auto* scan = std::get_if<LaserScan>(&record)) {
      ++scans;
      readings += scan->size();
      no_return += scan->CountNoReturn();
    }
  }
  ASSERT_GT(no_return, 0u);
  auto reader = OpenLog(Write("counts.clf", WriteCarmen(records)));
  while (reader->Next()) {
  }
  EXPECT_EQ(reader->stats().scans, scans);
  EXPECT_EQ(reader->stats().readings, readings);
  EXPECT_EQ(reader->stats().no_return_readings, no_return);
  EXPECT_EQ(reader->stats().comment_lines, 2u);
  EXPECT_EQ(reader->format(), LogFormat::kCarmen);
}

TEST_F(LogIo, WriterFormatsSpecialValues) {
  std::ostringstream text;
  CarmenWriter writer(text);
  LaserScan scan;
  scan.ranges_m = {std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), 0.1, 1e-320};
  scan.stamp = {1.5, "h", 2.0};
  writer.Write(scan);
  EXPECT_EQ(text.str(), "FLASER 5 nan inf -inf 0.1 1e-320 0 0 0 0 0 0 1.5 h 2\n");
  ParamRecord bad{"name with space", "v", {}};
  EXPECT_THROW(writer.Write(bad), std::invalid_argument);
  OdometryReading odom;
  odom.stamp.hostname = "";
  EXPECT_THROW(writer.Write(odom), std::invalid_argument);
}

TEST_F(LogIo, FlaserBeamGeometry) {
  struct Case {
    std::size_t n;
    double start_deg;
    double last_deg;
  };
  for (const Case c : {Case{180, -90.0, 89.0}, Case{181, -90.0, 90.0}, Case{360, -90.0, 89.5},
                       Case{361, -90.0, 90.0}}) {
    std::string line = "FLASER " + std::to_string(c.n);
    for (std::size_t i = 0; i < c.n; ++i) line += " 1.5";
    line += " 0 0 0 0 0 0 1.0 sim 1.0\n";
    const auto scan = NextScan(*OpenLog(Write("geometry.clf", line)));
    ASSERT_TRUE(scan.has_value());
    ASSERT_EQ(scan->size(), c.n);
    EXPECT_NEAR(scan->BeamAngle(0) * 180.0 / std::numbers::pi, c.start_deg, 1e-12) << c.n;
    EXPECT_NEAR(scan->BeamAngle(c.n - 1) * 180.0 / std::numbers::pi, c.last_deg, 1e-9) << c.n;
    EXPECT_EQ(scan->max_range_m, kDefaultFlaserMaxRange_m);
    EXPECT_TRUE(scan->has_odometry);
  }
}

TEST_F(LogIo, ParamsSetMaxRangeAndLaserOffsetAndOldParamLinesRead) {
  const fs::path path = Write("params.clf",
                              "PARAM robot_frontlaser_offset 0.25 nohost 0\n"
                              "FLASER 3 1.0 8.0 9.0 1 2 0.5 1.5 2.5 0.25 1.0 sim 1.0\n"
                              "PARAM robot_front_laser_max 8.0 2.0 sim 2.0\n"
                              "FLASER 3 1.0 8.0 9.0 1 2 0.5 1.5 2.5 0.25 3.0 sim 3.0\n");
  const std::vector<LogRecord> records = ReadAll(path);
  ASSERT_EQ(records.size(), 4u);
  const auto& param = std::get<ParamRecord>(records[0]);
  EXPECT_EQ(param.name, "robot_frontlaser_offset");
  EXPECT_EQ(param.value, "0.25");
  EXPECT_EQ(param.stamp.hostname, "nohost");
  const auto& first = std::get<LaserScan>(records[1]);
  EXPECT_EQ(first.max_range_m, kDefaultFlaserMaxRange_m);
  EXPECT_EQ(first.CountNoReturn(), 0u);
  EXPECT_EQ(first.robot_T_laser, (Pose2{0.25, 0.0, 0.0}));
  EXPECT_EQ(first.mounting, MountingSource::kParam);
  EXPECT_EQ(first.logged_laser_pose, (Pose2{1.0, 2.0, 0.5}));
  EXPECT_EQ(first.odom_T_robot, (Pose2{1.5, 2.5, 0.25}));
  const auto& second = std::get<LaserScan>(records[3]);
  EXPECT_EQ(second.max_range_m, 8.0);
  EXPECT_EQ(second.CountNoReturn(), 2u);  // 8.0 is at max range, 9.0 beyond
  EXPECT_EQ(std::get<ParamRecord>(records[2]).stamp.ipc_timestamp_s, 2.0);
}

// The laser mounting, source by source in the reader's order (log_io.hpp; issue 11).
// A FLASER line of one beam with laser pose `laser` and robot pose `robot` at time `t`.
std::string FlaserLine(const Pose2& laser, const Pose2& robot, double t) {
  std::ostringstream line;
  line.precision(17);
  line << "FLASER 1 2.0 " << laser.x << ' ' << laser.y << ' ' << laser.theta << ' ' << robot.x
       << ' ' << robot.y << ' ' << robot.theta << ' ' << t << " h " << t << '\n';
  return line.str();
}

TEST_F(LogIo, MountingComesFromTheParamFirst) {
  // A consistent laser-pose offset too, but the PARAM is stated: it wins from its line on.
  const Pose2 mounting{0.3, 0.0, 0.0};
  std::string text;
  for (int i = 0; i < 3; ++i) {
    const Pose2 robot{0.1 * i, 2.0, 0.7 * i};
    text += FlaserLine(robot * mounting, robot, i + 1.0);
    if (i == 0) text += "PARAM robot_frontlaser_offset 0.25 nohost 0\n";
  }
  const std::vector<LogRecord> records = ReadAll(Write("param.clf", text));
  ASSERT_EQ(records.size(), 4u);
  const auto& before = std::get<LaserScan>(records[0]);
  EXPECT_EQ(before.mounting, MountingSource::kLaserPose);
  for (const std::size_t i : {2u, 3u}) {
    const auto& scan = std::get<LaserScan>(records[i]);
    EXPECT_EQ(scan.mounting, MountingSource::kParam);
    EXPECT_EQ(scan.robot_T_laser, (Pose2{0.25, 0.0, 0.0}));
  }
}

TEST_F(LogIo, MountingParamsStateTheSideAndAngularOffsetToo) {
  // CARMEN's three mounting PARAMs; each one read is the PARAM mounting from its line on, the
  // others 0 until stated. The laser pose says something else and is ignored.
  const Pose2 robot{1.0, 2.0, 0.5};
  const std::string laser_line = FlaserLine(robot * Pose2{0.3, 0.0, 0.0}, robot, 1.0);
  const std::string text = "PARAM robot_frontlaser_side_offset -0.12 h 0\n" + laser_line +
                           "PARAM robot_frontlaser_offset 0.2 h 0\n"
                           "PARAM robot_frontlaser_angular_offset 0.05 h 0\n" +
                           laser_line;
  const std::vector<LogRecord> records = ReadAll(Write("side.clf", text));
  ASSERT_EQ(records.size(), 5u);
  const auto& side_only = std::get<LaserScan>(records[1]);
  EXPECT_EQ(side_only.mounting, MountingSource::kParam);
  EXPECT_EQ(side_only.robot_T_laser, (Pose2{0.0, -0.12, 0.0}));
  const auto& all_three = std::get<LaserScan>(records[4]);
  EXPECT_EQ(all_three.mounting, MountingSource::kParam);
  EXPECT_EQ(all_three.robot_T_laser, (Pose2{0.2, -0.12, 0.05}));
}

TEST_F(LogIo, MountingComesFromTheLaserPoseInTheRobotFrameWhenConsistent) {
  // The laser 0.2 m ahead and 0.05 m left, turned 0.1 rad: the logged laser pose is the robot
  // pose composed with that, whatever the robot's heading; FLASER and ROBOTLASER1 alike.
  const Pose2 mounting{0.2, 0.05, 0.1};
  std::string text;
  for (int i = 0; i < 5; ++i) {
    const Pose2 robot{1.0 + i, -2.0 * i, -3.0 + 1.3 * i};
    text += FlaserLine(robot * mounting, robot, i + 1.0);
  }
  const Pose2 robot{4.0, 1.0, 2.5};
  const Pose2 laser = robot * mounting;
  std::ostringstream rl;
  rl.precision(17);
  rl << "ROBOTLASER1 0 -1.5 3.1 0.7 81.9 0.01 0 1 1.0 0 " << laser.x << ' ' << laser.y << ' '
     << laser.theta << ' ' << robot.x << ' ' << robot.y << ' ' << robot.theta
     << " 0 0 0 0 0 9.0 h 9.0\n";
  text += rl.str();
  const std::vector<LogRecord> records = ReadAll(Write("laser_pose.clf", text));
  ASSERT_EQ(records.size(), 6u);
  for (const LogRecord& record : records) {
    const auto& scan = std::get<LaserScan>(record);
    EXPECT_EQ(scan.mounting, MountingSource::kLaserPose);
    EXPECT_NEAR(scan.robot_T_laser.x, 0.2, 1e-12);
    EXPECT_NEAR(scan.robot_T_laser.y, 0.05, 1e-12);
    EXPECT_NEAR(scan.robot_T_laser.theta, 0.1, 1e-12);
  }
}

TEST_F(LogIo, MountingIsThePivotWhenTheLaserPoseSaysNothingOrDisagrees) {
  // Equal poses (raw B21 logs), an offset below the threshold, and a corrected log whose
  // laser pose wanders against the odometry: all at the pivot.
  std::string equal, tiny, corrected;
  for (int i = 0; i < 4; ++i) {
    const Pose2 robot{0.5 * i, 0.1 * i, 0.3 * i};
    equal += FlaserLine(robot, robot, i + 1.0);
    tiny += FlaserLine(robot * Pose2{0.004, 0.0, 0.0}, robot, i + 1.0);
    corrected += FlaserLine(Pose2{robot.x + 0.3 * i * i, robot.y, robot.theta}, robot, i + 1.0);
  }
  for (const auto& [name, text] : {std::pair{"equal.clf", equal}, std::pair{"tiny.clf", tiny},
                                   std::pair{"corrected.clf", corrected}}) {
    SCOPED_TRACE(name);
    for (const LogRecord& record : ReadAll(Write(name, text))) {
      const auto& scan = std::get<LaserScan>(record);
      EXPECT_EQ(scan.mounting, MountingSource::kDefaultPivot);
      EXPECT_EQ(scan.robot_T_laser, Pose2{});
      EXPECT_TRUE(scan.StatesMounting());
    }
  }
}

TEST_F(LogIo, NativeScansStateNoMountingSoTheFilterDefaultApplies) {
  const std::vector<LogRecord> records =
      ReadAll(Write("native.log", "Odometry 0 0 0\nLaser 3 1 2 3\n"));
  ASSERT_EQ(records.size(), 2u);
  const auto& scan = std::get<LaserScan>(records[1]);
  EXPECT_EQ(scan.mounting, MountingSource::kNativeDefault);
  EXPECT_FALSE(scan.StatesMounting());
  EXPECT_STREQ(MountingSourceName(scan.mounting), "native_default");
}

TEST_F(LogIo, StatedLaserResolutionOverridesTheHalfCircleRule) {
  std::string ranges;
  for (int i = 0; i < 180; ++i) ranges += " 2";
  const fs::path path = Write("resolution.clf",
                              "PARAM laser_front_laser_resolution 1.0 0 h 0\n"
                              "FLASER 180" +
                                  ranges +
                                  " 0 0 0 0 0 0 1 h 1\n"
                                  "PARAM laser_front_laser_resolution 0.5 0 h 0\n"
                                  "FLASER 3 1 1 1 0 0 0 0 0 0 2 h 2\n");
  auto reader = OpenLog(path);
  const auto standard = NextScan(*reader);
  ASSERT_TRUE(standard.has_value());  // 1 deg agrees with the rule for 180 beams: unchanged
  EXPECT_EQ(standard->start_angle_rad, -std::numbers::pi / 2.0);
  EXPECT_EQ(standard->angle_increment_rad, std::numbers::pi / 180.0);
  const auto narrow = NextScan(*reader);
  ASSERT_TRUE(narrow.has_value());  // 3 beams at 0.5 deg, centred
  EXPECT_NEAR(narrow->BeamAngle(0), -0.5 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(narrow->BeamAngle(2), 0.5 * std::numbers::pi / 180.0, 1e-15);
}

TEST_F(LogIo, SkipsAndCountsOtherMessagesCommentsAndBlankLines) {
  const fs::path path = Write("skips.log",
                              "# comment\n"
                              "\n"
                              "NEFF 30\n"
                              "SYNC 1 2 3\n"
                              "ODOM 1 2 3 0 0 0 5 h 5\n"
                              "  # indented comment\n"
                              "RLASER 2 1 1 0 0 0 0 0 0 5 h 5\r\n"
                              "NEFF 31\n");
  auto reader = OpenLog(path);
  std::size_t records = 0;
  while (reader->Next()) ++records;
  const LogReadStats& stats = reader->stats();
  EXPECT_EQ(records, 1u);
  EXPECT_EQ(stats.lines, 8u);
  EXPECT_EQ(stats.comment_lines, 2u);
  EXPECT_EQ(stats.blank_lines, 1u);
  EXPECT_EQ(stats.message_counts.at("NEFF"), 2u);
  EXPECT_EQ(stats.message_counts.at("ODOM"), 1u);
  EXPECT_EQ(stats.skipped_counts.at("NEFF"), 2u);
  EXPECT_EQ(stats.skipped_counts.at("SYNC"), 1u);
  EXPECT_EQ(stats.skipped_counts.at("RLASER"), 1u);
  EXPECT_EQ(stats.skipped_counts.count("ODOM"), 0u);
}

TEST_F(LogIo, BeamCountMayChangeAndSmallTimeJitterIsAccepted) {
  const fs::path path = Write("changes.clf",
                              "FLASER 2 1 2 0 0 0 0 0 0 1000.5 h 1000.5\n"
                              "FLASER 3 1 2 3 0 0 0 0 0 0 1000.0 h 1000.0\n"
                              "FLASER 1 nan 0 0 0 0 0 0 1000.9 h 1000.9\n");
  auto reader = OpenLog(path);
  std::vector<std::size_t> sizes;
  while (auto scan = NextScan(*reader)) sizes.push_back(scan->size());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{2, 3, 1}));
  EXPECT_EQ(reader->stats().no_return_readings, 1u);
}

TEST_F(LogIo, ReadsGzippedLogsByContentNotName) {
  const std::vector<LogRecord> records = RandomRecords(21, 100);
  const std::string text = WriteCarmen(records);
  const fs::path path = dir_ / "log_without_gz_suffix.txt";
  gzFile gz = gzopen(path.c_str(), "wb");
  ASSERT_NE(gz, nullptr);
  ASSERT_EQ(gzwrite(gz, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  gzclose(gz);
  EXPECT_EQ(DetectLogFormat(path), LogFormat::kCarmen);
  const std::vector<LogRecord> read = ReadAll(path);
  ASSERT_EQ(read.size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) EXPECT_TRUE(SameRecord(records[i], read[i]));
}

TEST_F(LogIo, NativeLogPairsOdometryWithLaser) {
  const fs::path path = Write(
      "native.dat",
      "Laser 3 1 2 3\n"
      "Odometry 1.5 -2 0.25 \n"
      "Laser 181" +
          [] {
            std::string r;
            for (int i = 0; i < 181; ++i) r += i % 2 ? " 8.183001" : " 2.5";
            return r;
          }() +
          "\n");
  EXPECT_EQ(DetectLogFormat(path), LogFormat::kNative);
  auto reader = OpenLog(path);
  EXPECT_EQ(reader->format(), LogFormat::kNative);
  const auto first = NextScan(*reader);
  ASSERT_TRUE(first.has_value());
  EXPECT_FALSE(first->has_odometry);
  EXPECT_FALSE(first->has_timestamp);
  EXPECT_EQ(first->stamp.ipc_timestamp_s, 0.0);
  const auto second = NextScan(*reader);
  ASSERT_TRUE(second.has_value());
  EXPECT_TRUE(second->has_odometry);
  EXPECT_EQ(second->odom_T_robot, (Pose2{1.5, -2.0, 0.25}));
  EXPECT_EQ(second->kind, LaserMessageKind::kNative);
  EXPECT_EQ(second->stamp.ipc_timestamp_s, 1.0);
  EXPECT_EQ(second->size(), 181u);
  EXPECT_NEAR(second->BeamAngle(180), std::numbers::pi / 2.0, 1e-12);
  EXPECT_EQ(second->CountNoReturn(), 90u);
  EXPECT_FALSE(NextScan(*reader).has_value());
  EXPECT_EQ(reader->stats().no_return_readings, 90u);
  EXPECT_EQ(reader->stats().message_counts.at("Odometry"), 1u);

  // Written as FLASER, a native scan reads back with its ranges, odometry and index stamp.
  std::ostringstream text;
  CarmenWriter(text).Write(*second);
  const auto again = NextScan(*OpenLog(Write("native_as.clf", text.str())));
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(SameVector(again->ranges_m, second->ranges_m));
  EXPECT_EQ(again->odom_T_robot, second->odom_T_robot);
  EXPECT_EQ(again->stamp.ipc_timestamp_s, 1.0);
}

TEST_F(LogIo, FormatIsForcedWhenAsked) {
  const fs::path path = Write("native.clf", "Odometry 0 0 0\nLaser 1 1.0\n");
  auto reader = OpenLog(path, LogFormat::kCarmen);  // a CARMEN reader skips what it does not know
  EXPECT_FALSE(NextScan(*reader).has_value());
  EXPECT_EQ(reader->stats().skipped_counts.at("Laser"), 1u);
}

TEST_F(LogIo, ReadsARobotLaser1Line) {
  // The layout of ROBOTLASER1 in Freiburg's CARMEN logs (5 beams, no remissions).
  const fs::path path = Write("robotlaser.clf",
                              "ROBOTLASER1 0 -1.570796 3.141593 0.785398 81.9 0.01 0 5 1.1 2.2 "
                              "81.9 nan 0.5 0 10.1 20.2 0.3 10.0 20.0 0.3 0.2 -0.1 0.5 0.6 1e6 "
                              "1121257035.418 nohost 0.123\n");
  const auto scan = NextScan(*OpenLog(path));
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->kind, LaserMessageKind::kRobotLaser1);
  EXPECT_EQ(scan->size(), 5u);
  EXPECT_EQ(scan->start_angle_rad, -1.570796);
  EXPECT_EQ(scan->fov_rad, 3.141593);
  EXPECT_EQ(scan->angle_increment_rad, 0.785398);
  EXPECT_EQ(scan->max_range_m, 81.9);
  EXPECT_EQ(scan->accuracy_m, 0.01);
  EXPECT_EQ(scan->CountNoReturn(), 2u);  // 81.9 at max range, nan
  EXPECT_TRUE(scan->remissions.empty());
  EXPECT_EQ(scan->logged_laser_pose, (Pose2{10.1, 20.2, 0.3}));
  EXPECT_EQ(scan->odom_T_robot, (Pose2{10.0, 20.0, 0.3}));
  EXPECT_EQ(scan->translational_velocity_mps, 0.2);
  EXPECT_EQ(scan->rotational_velocity_radps, -0.1);
  EXPECT_EQ(scan->forward_safety_dist_m, 0.5);
  EXPECT_EQ(scan->side_safety_dist_m, 0.6);
  EXPECT_EQ(scan->turn_axis, 1e6);
  EXPECT_EQ(scan->stamp.ipc_timestamp_s, 1121257035.418);  // epoch seconds kept as read
  EXPECT_EQ(scan->stamp.hostname, "nohost");
  EXPECT_EQ(scan->stamp.logger_timestamp_s, 0.123);
  std::ostringstream text;
  CarmenWriter(text).Write(*scan);
  const auto again = NextScan(*OpenLog(Write("again.clf", text.str())));
  ASSERT_TRUE(again.has_value());
  EXPECT_TRUE(SameScan(*scan, *again));
}

TEST_F(LogIo, RobotLaser1RemissionCountMustAgree) {
  const fs::path path = Write("remissions.clf",
                              "ROBOTLASER1 0 -1.5 3.1 0.7 81.9 0.01 0 2 1.0 2.0 3 0.5 0.5 "
                              "0 0 0 0 0 0 0 0 0 0 0 1.0 h 1.0\n");
  try {
    NextScan(*OpenLog(path));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.field(), "num_remissions");
  }
}

TEST_F(LogIo, StreamsHaveTheirOwnClocks) {
  // ODOM time earlier than the laser's is fine: each stream is checked on its own.
  const fs::path path = Write("clocks.clf",
                              "FLASER 1 1.0 0 0 0 0 0 0 100.0 h 100.0\n"
                              "ODOM 0 0 0 0 0 0 50.0 h 50.0\n"
                              "TRUEPOS 0 0 0 0 0 0 10.0 h 10.0\n"
                              "FLASER 1 1.0 0 0 0 0 0 0 101.0 h 101.0\n"
                              "ODOM 0 0 0 0 0 0 0 h 0\n"
                              "ODOM 0 0 0 0 0 0 51.0 h 51.0\n"
                              "FLASER 1 1.0 0 0 0 0 0 0 98.5 h 98.5");  // no final newline
  auto reader = OpenLog(path);
  std::size_t records = 0;
  try {
    while (reader->Next()) ++records;
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(records, 6u);
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.field(), "ipc_timestamp");
  }
}

TEST_F(LogIo, IgnoredTimestampsGiveFileOrderAndTheirProblemsAreCounted) {
  const fs::path path = Write("stamps.clf",
                              "FLASER 1 1.0 0 0 0 0 0 0 100.0 h 100.0\n"
                              "ODOM 0 0 0 0 0 0 0 h 0\n"
                              "FLASER 1 1.0 0 0 0 0 0 0 50.0 h 50.0\n"
                              "ODOM 0 0 0 0 0 0 3e-86 h 3e-86\n"
                              "FLASER 1 1.0 0 0 0 0 0 0 20.0 h 20.0\n");
  try {
    ReadAll(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("--ignore-timestamps"), std::string::npos) << e.what();
  }
  LogReadOptions options;
  options.ignore_timestamps = true;
  auto reader = OpenLog(path, options);
  std::vector<LogRecord> records;
  while (auto record = reader->Next()) records.push_back(std::move(*record));
  ASSERT_EQ(records.size(), 5u);
  // Scans stamped by their index, other records by the index of the scan that follows.
  const double expected[] = {0, 1, 1, 2, 2};
  for (std::size_t i = 0; i < records.size(); ++i) {
    const MessageStamp& stamp = std::visit([](const auto& r) { return r.stamp; }, records[i]);
    EXPECT_EQ(stamp.ipc_timestamp_s, expected[i]) << i;
    EXPECT_EQ(stamp.logger_timestamp_s, expected[i]) << i;
    EXPECT_EQ(stamp.hostname, "h");
  }
  EXPECT_FALSE(std::get<LaserScan>(records[0]).has_timestamp);
  EXPECT_EQ(reader->stats().zero_timestamps, 1u);
  EXPECT_EQ(reader->stats().backward_timestamps, 2u);
  EXPECT_EQ(reader->stats().max_backward_step_s, 50.0);
}

TEST_F(LogIo, NumbersOutsideTheLimitsAreLocatedErrorsWithTheRange) {
  struct Case {
    const char* text;
    const char* field;
    const char* range;
  };
  for (const Case c : {
           Case{"ODOM 1e15 0 0 0 0 0 1 h 1\n", "x", "[-1e+07, 1e+07] m"},
           Case{"ODOM 0 0 1e308 0 0 0 1 h 1\n", "theta", "[-1e+06, 1e+06] rad"},
           Case{"ODOM 0 0 0 0 0 0 -1e308 h 1\n", "ipc_timestamp", "[0, 1e+10] s"},
           Case{"TRUEPOS 0 0 0 0 0 0 1 h 2e10\n", "logger_timestamp", "[0, 1e+10] s"},
           Case{"PARAM robot_frontlaser_offset 1e308 h 0\n", "robot_frontlaser_offset",
                "[-10, 10] m"},
           Case{"PARAM robot_frontlaser_side_offset -11 h 0\n", "robot_frontlaser_side_offset",
                "[-10, 10] m"},
           Case{"PARAM robot_frontlaser_angular_offset 4 h 0\n",
                "robot_frontlaser_angular_offset", "[-3.14159"},
           Case{"PARAM robot_front_laser_max 1e4 h 0\n", "robot_front_laser_max", "[0, 1000] m"},
           Case{"PARAM laser_front_laser_resolution 90 h 0\n", "laser_front_laser_resolution",
                "[0, 45] deg"},
           Case{"FLASER 100001 0 0 0 0 0 0 1 h 1\n", "num_readings", "[0, 100000]"},
           Case{"ROBOTLASER1 0 -1.5 3.1 0.7 1e9 0.01 0 0 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n",
                "max_range", "[0, 1000] m"},
           Case{"ROBOTLASER1 0 -1.5 3.1 1 80 0.01 0 9 1 1 1 1 1 1 1 1 1 0 0 0 0 0 0 0 0 0 0 0 0 0 "
                "1 h 1\n",
                "angular_res", "span more than a full turn"},
       }) {
    try {
      auto reader = OpenLog(Write("limits.clf", c.text), LogFormat::kCarmen);
      while (reader->Next()) {
      }
      ADD_FAILURE() << "no InputError for " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << c.text;
      EXPECT_EQ(e.line(), 1) << c.text;
      EXPECT_NE(std::string(e.what()).find(c.range), std::string::npos) << e.what();
    }
  }
}

TEST_F(LogIo, LinesLongerThanTheBufferAreRead) {
  std::string line = "FLASER 100000";
  for (int i = 0; i < 100000; ++i) line += " 12.345";
  line += " 0 0 0 0 0 0 1 h 1\nODOM 1 2 3 0 0 0 2 h 2\n";
  const fs::path path = Write("long.clf", line);
  auto reader = OpenLog(path);
  const auto scan = NextScan(*reader);
  ASSERT_TRUE(scan.has_value());
  EXPECT_EQ(scan->size(), 100000u);
  EXPECT_EQ(scan->ranges_m.back(), 12.345);
  const auto odom = reader->Next();
  ASSERT_TRUE(odom.has_value());
  EXPECT_EQ(std::get<OdometryReading>(*odom).odom_T_robot, (Pose2{1.0, 2.0, 3.0}));
}

TEST_F(LogIo, BadParamValuesAndNonFinitePosesAreErrors) {
  struct Case {
    const char* text;
    const char* field;
  };
  for (const Case c :
       {Case{"PARAM robot_front_laser_max -3 0 h 0\n", "robot_front_laser_max"},
        Case{"PARAM robot_frontlaser_offset abc 0 h 0\n", "robot_frontlaser_offset"},
        Case{"ODOM nan 0 0 0 0 0 1 h 1\n", "x"}, Case{"ODOM 0 0 0 0 0 0 1 h 1 extra\n", "ODOM"},
        Case{"FLASER -1 0 0 0 0 0 0 1 h 1\n", "num_readings"},
        Case{"TRUEPOS 0 0 0 0 0 0 inf h 1\n", "ipc_timestamp"}, Case{"1.0 2.0 3.0\n", "keyword"}}) {
    try {
      auto reader = OpenLog(Write("bad.clf", c.text), LogFormat::kCarmen);
      while (reader->Next()) {
      }
      ADD_FAILURE() << "no InputError for " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), c.field) << c.text;
      EXPECT_EQ(e.line(), 1) << c.text;
    }
  }
}

TEST_F(LogIo, DamagedLogsGiveInputErrorsNeverCrashes) {
  // Random byte edits of a valid log: every outcome is a clean read or an InputError.
  const std::string text = WriteCarmen(RandomRecords(31, 12));
  const std::string native =
      "Odometry 1 2 0.5\nLaser 5 1 2 3 4 5\nOdometry 1.5 2 0.5\nLaser 3 1 2 3\n";
  Random random(99);
  const std::string alphabet = " \n\t#-+.e0123456789nainfFLASERODOMPARAM\x01";
  std::size_t errors = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::string damaged = trial % 3 == 0 ? native : text;
    const std::size_t edits = 1 + random.Index(4);
    for (std::size_t k = 0; k < edits; ++k) {
      const std::size_t at = random.Index(damaged.size());
      switch (random.Index(3)) {
        case 0:
          damaged[at] = alphabet[random.Index(alphabet.size())];
          break;
        case 1:
          damaged.erase(at, 1 + random.Index(20));
          break;
        default:
          damaged.insert(at, 1, alphabet[random.Index(alphabet.size())]);
      }
      if (damaged.empty()) damaged = "#";
    }
    const fs::path path = Write("damaged.clf", damaged);
    try {
      auto reader = OpenLog(path);
      while (reader->Next()) {
      }
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(e.file(), path.string());
    }
  }
  EXPECT_GT(errors, 100u);  // the edits do break most logs
}

TEST(LogIoRealLogs, Loop5NativeLog) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "dpslam/loop5.log";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  EXPECT_EQ(DetectLogFormat(path), LogFormat::kNative);
  auto reader = OpenLog(path);
  std::size_t scans = 0;
  double path_m = 0.0;
  std::optional<Pose2> last;
  while (auto scan = NextScan(*reader)) {
    ++scans;
    EXPECT_EQ(scan->size(), 181u);
    ASSERT_TRUE(scan->has_odometry);
    if (last) path_m += std::hypot(scan->odom_T_robot.x - last->x, scan->odom_T_robot.y - last->y);
    last = scan->odom_T_robot;
  }
  EXPECT_EQ(scans, 551u);
  EXPECT_GT(path_m, 55.0);
  EXPECT_LT(path_m, 58.0);
  const LogReadStats& stats = reader->stats();
  EXPECT_EQ(stats.readings, 551u * 181u);
  // Readings of about 8.18 m (8.183, 8.187, 8.191) are no return; there are 6726 of them.
  EXPECT_EQ(stats.no_return_readings, 6726u);
}

TEST(LogIoRealLogs, AcesGzippedCarmenLog) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "carmen/aces-corrected.log.gz";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  EXPECT_EQ(DetectLogFormat(path), LogFormat::kCarmen);
  auto reader = OpenLog(path);
  std::size_t scans = 0;
  while (auto scan = NextScan(*reader)) {
    ++scans;
    EXPECT_EQ(scan->size(), 180u);
    EXPECT_TRUE(scan->has_odometry);
    EXPECT_EQ(scan->odom_T_robot, scan->logged_laser_pose);  // corrected: both triples agree
  }
  EXPECT_EQ(scans, 440u);
  const LogReadStats& stats = reader->stats();
  EXPECT_EQ(stats.message_counts.at("FLASER"), 440u);
  EXPECT_EQ(stats.message_counts.at("ODOM"), 7814u);
  EXPECT_EQ(stats.message_counts.at("PARAM"), 4u);
  EXPECT_EQ(stats.skipped_counts.at("NEFF"), 440u);
  EXPECT_EQ(stats.comment_lines, 2u);
}

}  // namespace
}  // namespace dpslam
