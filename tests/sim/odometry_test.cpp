// Wheel-encoder odometry: its error statistics over many seeded runs match the configured
// radius error, wheel-base error and noise (DESIGN.md section 4).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dpsim/scenes.hpp"
#include "dpsim/simulator.hpp"

namespace dpsim {
namespace {

struct Stats {
  double mean = 0.0;
  double stddev = 0.0;
};

Stats Summarise(const std::vector<double>& values) {
  Stats s;
  for (double v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  for (double v : values) s.stddev += (v - s.mean) * (v - s.mean);
  s.stddev = std::sqrt(s.stddev / static_cast<double>(values.size() - 1));
  return s;
}

TEST(Odometry, RadiusErrorBendsTheTruePathAsPredicted) {
  Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{0.5, 0.0, 10.0}});
  scenario.odometry.left_radius_error = 0.02;
  Simulator simulator(scenario, 1);
  simulator.Run({});
  // The left wheel rolls 2 % further: the robot turns right at (0.5 - 0.51) / 0.5 rad/s.
  EXPECT_NEAR(simulator.true_pose().theta, -0.02 * 10.0, 1e-4);
  // The encoders count the commanded turns: odometry believes in a straight 5 m.
  EXPECT_NEAR(simulator.odometry_pose().x, 5.0, 1e-3);
  EXPECT_NEAR(simulator.odometry_pose().theta, 0.0, 1e-3);
}

TEST(Odometry, WheelBaseErrorScalesTurns) {
  Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{0.0, 1.0, 2.5}});
  scenario.odometry.wheel_base_error = 0.05;
  Simulator simulator(scenario, 1);
  simulator.Run({});
  EXPECT_NEAR(simulator.odometry_pose().theta, 2.5, 1e-3);
  EXPECT_NEAR(simulator.true_pose().theta, 2.5 / 1.05, 1e-3);
}

TEST(Odometry, QuantisationIsTheTickSize) {
  Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{0.5, 0.0, 2.0}});
  scenario.odometry.ticks_per_rev = 64;  // 9.8 mm of travel per tick
  Simulator simulator(scenario, 1);
  simulator.Run({});
  const double tick_m = 2.0 * std::numbers::pi * 0.1 / 64.0;
  EXPECT_LE(std::abs(simulator.odometry_pose().x - 1.0), tick_m);
}

TEST(Odometry, NoiseStatisticsOverSeededRuns) {
  const double noise = 0.01;     // m after 1 m of wheel travel
  const double distance = 5.0;   // m
  Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{0.5, 0.0, distance / 0.5}});
  scenario.odometry.noise = noise;
  scenario.odometry.ticks_per_rev = 1 << 16;
  std::vector<double> heading, along;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    Simulator simulator(scenario, seed);
    simulator.Run({});
    heading.push_back(simulator.odometry_pose().theta - simulator.true_pose().theta);
    along.push_back(simulator.odometry_pose().x - simulator.true_pose().x);
  }
  // Each wheel's error is a random walk with sigma noise * sqrt(distance); the heading error is
  // their difference over the wheel base, the distance error their mean.
  const double wheel_sigma = noise * std::sqrt(distance);
  const Stats h = Summarise(heading);
  const Stats a = Summarise(along);
  const double heading_sigma = std::sqrt(2.0) * wheel_sigma / scenario.robot.wheel_base_m;
  const double along_sigma = wheel_sigma / std::sqrt(2.0);
  EXPECT_NEAR(h.mean, 0.0, 3.0 * heading_sigma / std::sqrt(120.0));
  EXPECT_NEAR(h.stddev, heading_sigma, 0.2 * heading_sigma);
  EXPECT_NEAR(a.mean, 0.0, 3.0 * along_sigma / std::sqrt(120.0) + 0.005);
  EXPECT_NEAR(a.stddev, along_sigma, 0.2 * along_sigma);
}

TEST(Odometry, StartsAtTheTrueStartPose) {
  Scenario scenario = CommandScenario(OpenWorld(), {3.0, -1.0, 2.0}, {{0.5, 0.0, 1.0}});
  Simulator simulator(scenario, 1);
  EXPECT_EQ(simulator.odometry_pose(), simulator.true_pose());
  std::vector<dpslam::OdometryReading> readings;
  SimulationSink sink;
  sink.on_odometry = [&](const dpslam::OdometryReading& r) { readings.push_back(r); };
  simulator.Run(sink);
  ASSERT_EQ(readings.size(), 21u);  // 20 Hz from t = 0 to t = 1 s
  EXPECT_NEAR(readings.front().odom_T_robot.x, 3.0, 1e-6);
  EXPECT_NEAR(readings.back().stamp.ipc_timestamp_s, 1.0, 1e-9);
  EXPECT_NEAR(readings.back().translational_velocity_mps, 0.5, 0.01);
}

}  // namespace
}  // namespace dpsim
