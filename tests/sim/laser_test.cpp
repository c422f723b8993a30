// The laser against closed-form distances in a box room (DESIGN.md section 4).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "dpsim/scenes.hpp"
#include "dpsim/simulator.hpp"
#include "dpsim/world.hpp"

namespace dpsim {
namespace {

// Distance from a point inside the axis-aligned box [0, w] x [0, h] to its boundary along angle.
double BoxDistance(double x, double y, double angle, double w, double h) {
  const double c = std::cos(angle), s = std::sin(angle);
  double best = std::numeric_limits<double>::infinity();
  if (c > 1e-12) best = std::min(best, (w - x) / c);
  if (c < -1e-12) best = std::min(best, -x / c);
  if (s > 1e-12) best = std::min(best, (h - y) / s);
  if (s < -1e-12) best = std::min(best, -y / s);
  return best;
}

std::vector<dpslam::LaserScan> Scans(const Scenario& scenario, std::uint64_t seed) {
  std::vector<dpslam::LaserScan> scans;
  Simulator simulator(scenario, seed);
  SimulationSink sink;
  sink.on_scan = [&](const dpslam::LaserScan& scan, const dpslam::TruePoseReading&) {
    scans.push_back(scan);
  };
  simulator.Run(sink);
  return scans;
}

TEST(Laser, RangesMatchBoxRoomWithinNoise) {
  const double w = 6.0, h = 4.0, sigma = 0.01;
  const Pose2 robot{2.0, 1.5, 0.3};
  Scenario scenario = CommandScenario(BoxRoomWorld(w, h), robot, {{0.0, 0.0, 2.0}});
  scenario.laser.range_sigma_m = sigma;
  const auto scans = Scans(scenario, 11);
  ASSERT_EQ(scans.size(), 11u);  // 5 Hz from t = 0 to t = 2 s
  const Pose2 laser = robot * Pose2{scenario.robot.laser_offset_m, 0.0, 0.0};
  double sum_sq = 0.0;
  std::size_t n = 0;
  for (const auto& scan : scans) {
    ASSERT_EQ(scan.size(), 181u);
    EXPECT_NEAR(scan.BeamAngle(0), -std::numbers::pi / 2, 1e-12);
    EXPECT_NEAR(scan.BeamAngle(180), std::numbers::pi / 2, 1e-12);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const double expected = BoxDistance(laser.x, laser.y, laser.theta + scan.BeamAngle(i), w, h);
      const double error = scan.ranges_m[i] - expected;
      ASSERT_LT(std::abs(error), 5.0 * sigma) << "beam " << i << " expected " << expected;
      sum_sq += error * error;
      ++n;
    }
  }
  const double rms = std::sqrt(sum_sq / static_cast<double>(n));
  EXPECT_NEAR(rms, sigma, 0.1 * sigma);
}

TEST(Laser, BeyondMaxRangeReadsExactlyMax) {
  Scenario scenario = CommandScenario(BoxRoomWorld(20.0, 4.0), {1.0, 2.0, 0.0}, {{0.0, 0.0, 0.5}});
  scenario.laser.max_range_m = 5.0;
  scenario.laser.range_sigma_m = 0.02;
  const auto scans = Scans(scenario, 2);
  ASSERT_FALSE(scans.empty());
  const auto& scan = scans.front();
  EXPECT_EQ(scan.max_range_m, 5.0);
  EXPECT_EQ(scan.ranges_m[90], 5.0);  // straight ahead: the far wall is 18.75 m away
  std::size_t at_max = 0;
  for (double r : scan.ranges_m) {
    EXPECT_LE(r, 5.0);
    at_max += r == 5.0 ? 1 : 0;
  }
  EXPECT_GT(at_max, 20u);
}

TEST(Laser, ConfigurableBeamsAndFov) {
  Scenario scenario = CommandScenario(BoxRoomWorld(6.0, 6.0), {3.0, 3.0, 0.0}, {{0.0, 0.0, 0.5}});
  scenario.laser.beams = 361;
  scenario.laser.fov_deg = 270.0;
  const auto scans = Scans(scenario, 2);
  ASSERT_FALSE(scans.empty());
  EXPECT_EQ(scans.front().size(), 361u);
  EXPECT_NEAR(scans.front().BeamAngle(0), -0.75 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(scans.front().angle_increment_rad, 0.75 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_EQ(scans.front().kind, dpslam::LaserMessageKind::kRobotLaser1);  // not FLASER geometry
  EXPECT_NEAR(scans.front().fov_rad, 1.5 * std::numbers::pi, 1e-12);
}

TEST(Laser, DropoutAndSpuriousRatesMatch) {
  Scenario scenario = CommandScenario(BoxRoomWorld(6.0, 4.0), {2.0, 2.0, 0.0}, {{0.0, 0.0, 10.0}});
  scenario.laser.dropout_rate = 0.05;
  scenario.laser.spurious_rate = 0.03;
  const auto scans = Scans(scenario, 5);
  const Pose2 laser{2.25, 2.0, 0.0};
  std::size_t dropped = 0, short_readings = 0, total = 0;
  for (const auto& scan : scans) {
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const double expected = BoxDistance(laser.x, laser.y, scan.BeamAngle(i), 6.0, 4.0);
      dropped += scan.ranges_m[i] == scan.max_range_m ? 1 : 0;
      short_readings += scan.ranges_m[i] < expected - 1e-3 ? 1 : 0;
      ++total;
    }
  }
  const double n = static_cast<double>(total);
  EXPECT_NEAR(static_cast<double>(dropped) / n, 0.05, 0.01);
  // Spurious readings are drawn only for beams that were not dropped.
  EXPECT_NEAR(static_cast<double>(short_readings) / n, 0.03 * 0.95, 0.01);
}

TEST(Laser, MountingOffsetAndOdometryInScan) {
  Scenario scenario = CommandScenario(BoxRoomWorld(6.0, 4.0), {2.0, 2.0, 0.5}, {{0.0, 0.0, 0.5}});
  scenario.robot.laser_offset_m = 0.2;
  const auto scans = Scans(scenario, 1);
  ASSERT_FALSE(scans.empty());
  const auto& scan = scans.front();
  EXPECT_EQ(scan.robot_T_laser.x, 0.2);
  EXPECT_TRUE(scan.has_odometry);
  EXPECT_NEAR(scan.odom_T_robot.x, 2.0, 1e-12);
  EXPECT_NEAR(scan.logged_laser_pose.x, 2.0 + 0.2 * std::cos(0.5), 1e-12);
  EXPECT_EQ(scan.stamp.hostname, "dpsim");
  EXPECT_EQ(scan.kind, dpslam::LaserMessageKind::kFlaser);
}

TEST(Laser, SeesTheWallsOfAnImageWorld) {
  // worlds/image_rooms.pgm: 5 cm pixels; the central block's lower face at y = 3.0 m, the
  // outer wall's inner face at y = 0.65 m. Outlines run through boundary pixel centres, so
  // surfaces sit up to half a pixel (2.5 cm) inside the occupied region.
  const World world = LoadWorld(std::string(DPSLAM_SOURCE_DIR) + "/worlds/image_rooms.yaml");
  ASSERT_TRUE(world.image.has_value());
  ASSERT_FALSE(world.image_outlines.empty());
  const Pose2 robot{4.0, 2.0, 0.0};
  const Scenario scenario = CommandScenario(world, robot, {{0.0, 0.0, 0.2}});
  const auto scans = Scans(scenario, 1);
  ASSERT_FALSE(scans.empty());
  const auto& scan = scans.front();
  EXPECT_NEAR(scan.ranges_m[180], 3.0 - 2.0, 0.03);   // +90 deg: up to the block
  EXPECT_NEAR(scan.ranges_m[0], 2.0 - 0.65, 0.03);    // -90 deg: down to the outer wall
}

}  // namespace
}  // namespace dpsim
