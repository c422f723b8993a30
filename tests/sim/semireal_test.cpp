// Semi-real logs (dpsim/semireal.hpp): the synthetic odometry's biases and noise, determinism,
// and a semi-real log of the ACES building read back.

#include "dpsim/semireal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "dpslam/io/log_io.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace dpsim {
namespace {

// A square of 4 x 2 m legs in 0.1 m steps, turning 90 degrees in 0.3 rad steps at the corners.
std::vector<Pose2> SquarePath() {
  std::vector<Pose2> path{{0.0, 0.0, 0.0}};
  for (int leg = 0; leg < 4; ++leg) {
    for (int i = 0; i < 20; ++i) path.push_back(path.back() * Pose2{0.1, 0.0, 0.0});
    const double quarter = std::numbers::pi / 2.0;
    for (double turned = 0.0; turned < quarter - 1e-9; turned += 0.3) {
      path.push_back(path.back() * Pose2{0.0, 0.0, std::min(0.3, quarter - turned)});
    }
  }
  return path;
}

// A straight line of `steps` steps of 0.1 m along x.
std::vector<Pose2> StraightLine(int steps) {
  std::vector<Pose2> line{{0.0, 0.0, 0.0}};
  for (int i = 0; i < steps; ++i) line.push_back(line.back() * Pose2{0.1, 0.0, 0.0});
  return line;
}

// Odometry options with no bias, drift or noise: each test sets the one it checks.
SyntheticOdometryOptions ExactOdometry() {
  SyntheticOdometryOptions options;
  options.scale_error = 0.0;
  options.turn_error = 0.0;
  options.drift_rad_per_m = 0.0;
  options.noise_m = 0.0;
  options.noise_rad = 0.0;
  return options;
}

TEST(SyntheticOdometry, WithoutNoiseScalesEveryMotion) {
  const std::vector<Pose2> truth = SquarePath();
  SyntheticOdometryOptions options = ExactOdometry();
  options.scale_error = 0.05;
  options.turn_error = -0.03;
  const std::vector<Pose2> odometry = SyntheticOdometry(truth, options);
  ASSERT_EQ(odometry.size(), truth.size());
  EXPECT_EQ(odometry[0], truth[0]);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Pose2 t = dpslam::Between(truth[k - 1], truth[k]);
    const Pose2 o = dpslam::Between(odometry[k - 1], odometry[k]);
    ASSERT_NEAR(o.x, 1.05 * t.x, 1e-9) << k;
    ASSERT_NEAR(o.y, 1.05 * t.y, 1e-9) << k;
    ASSERT_NEAR(o.theta, 0.97 * t.theta, 1e-9) << k;
  }
}

TEST(SyntheticOdometry, DriftTurnsPerMetre) {
  SyntheticOdometryOptions options = ExactOdometry();
  options.drift_rad_per_m = 0.01;
  EXPECT_NEAR(SyntheticOdometry(StraightLine(100), options).back().theta, 0.1, 1e-9);  // 10 m
}

TEST(SyntheticOdometry, NoiseGrowsWithTheSquareRootOfDistanceAndIsSeeded) {
  const std::vector<Pose2> line = StraightLine(4000);
  SyntheticOdometryOptions options = ExactOdometry();
  options.noise_m = 0.02;
  const std::vector<Pose2> odometry = SyntheticOdometry(line, options);
  double sum_sq = 0.0;
  for (std::size_t k = 1; k < odometry.size(); ++k) {
    const double error = dpslam::Between(odometry[k - 1], odometry[k]).x - 0.1;
    sum_sq += error * error;
  }
  const double sigma = std::sqrt(sum_sq / 4000.0);
  EXPECT_NEAR(sigma, 0.02 * std::sqrt(0.1), 0.1 * 0.02 * std::sqrt(0.1));
  EXPECT_EQ(SyntheticOdometry(line, options), odometry);
  options.seed = 2;
  EXPECT_NE(SyntheticOdometry(line, options), odometry);
}

TEST(SemiRealLog, AcesReadsBackWithItsScansTruthAndOdometry) {
  const std::filesystem::path aces =
      std::filesystem::path(DPSLAM_SHARED_DATA_DIR) / "carmen/aces-corrected.log.gz";
  if (!std::filesystem::exists(aces)) GTEST_SKIP() << "no " << aces;
  const auto dir = std::filesystem::temp_directory_path() / "dpsim_semireal_test";
  SemiRealOptions options;
  const SemiRealSummary summary = WriteSemiRealLog(aces, dir, options);
  EXPECT_EQ(summary.scans, 440u);
  EXPECT_GT(summary.odometry_end_error_m, 0.5);  // 2 % biases over the building's loops
  const dpslam::Trajectory truth = dpslam::ReadTum(dir / "truth.tum");
  const dpslam::Trajectory odometry = dpslam::ReadTum(dir / "odometry.tum");
  ASSERT_EQ(truth.size(), 440u);
  ASSERT_EQ(odometry.size(), 440u);
  auto reader = dpslam::OpenLog(dir / "log.clf");
  std::size_t k = 0;
  while (std::optional<dpslam::LaserScan> scan = dpslam::NextScan(*reader)) {
    ASSERT_LT(k, truth.size());
    EXPECT_EQ(scan->size(), 180u);
    EXPECT_EQ(scan->mounting,
              dpslam::MountingSource::kParam);  // the input's PARAM robot_frontlaser_offset 0.0
    EXPECT_DOUBLE_EQ(scan->stamp.ipc_timestamp_s, static_cast<double>(k + 1));
    EXPECT_NEAR(scan->odom_T_robot.x, odometry[k].pose.x, 1e-6);
    EXPECT_NEAR(scan->odom_T_robot.y, odometry[k].pose.y, 1e-6);
    ++k;
  }
  EXPECT_EQ(k, 440u);
  EXPECT_NEAR(odometry[0].pose.x, truth[0].pose.x, 1e-9);
  std::filesystem::remove_all(dir);
}

// The corrected Freiburg campus log's stamps go back (to 3.7e-86 s at its line 10007, which
// `dpslam info` refuses without --ignore-timestamps); the semi-real log restamps, so it reads
// the input in file order and its own stamps rise from the period.
TEST(SemiRealLog, FreiburgCampusIsReadInFileOrderAndRestamped) {
  const std::filesystem::path campus =
      std::filesystem::path(DPSLAM_SHARED_DATA_DIR) / "carmen/freiburg-campus-corrected.log.gz";
  if (!std::filesystem::exists(campus)) GTEST_SKIP() << "no " << campus;
  const auto dir = std::filesystem::temp_directory_path() / "dpsim_semireal_campus_test";
  SemiRealOptions options;
  options.period_s = 0.5;
  const SemiRealSummary summary = WriteSemiRealLog(campus, dir, options);
  EXPECT_EQ(summary.scans, 2008u);
  auto reader = dpslam::OpenLog(dir / "log.clf");  // stamps checked: they must be in order
  std::size_t k = 0;
  while (std::optional<dpslam::LaserScan> scan = dpslam::NextScan(*reader)) {
    EXPECT_EQ(scan->size(), 360u);
    EXPECT_DOUBLE_EQ(scan->stamp.ipc_timestamp_s, 0.5 * static_cast<double>(k + 1));
    ++k;
  }
  EXPECT_EQ(k, 2008u);
  EXPECT_EQ(reader->stats().zero_timestamps, 0u);
  EXPECT_EQ(dpslam::ReadTum(dir / "truth.tum").size(), 2008u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dpsim
