// SummarizeLog, behind `dpslam info` (DESIGN.md section 2), on small logs and the real ones.

#include "dpslam/io/log_summary.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace dpslam {
namespace {

namespace fs = std::filesystem;

TEST(LogSummary, OdometryFromOdomMessagesWhenScansHaveNone) {
  const fs::path path =
      fs::temp_directory_path() / ("dpslam_summary_" + std::to_string(::getpid()) + ".log");
  std::ofstream(path) << "Laser 2 1 2\n"  // native, a scan before any Odometry
                         "# a comment\n";
  std::ofstream(path, std::ios::app) << "Odometry 0 0 0\nLaser 3 1 9 2\nOdometry 3 4 0\n";
  const LogSummary s = SummarizeLog(path);
  fs::remove(path);
  EXPECT_EQ(s.format, LogFormat::kNative);
  EXPECT_EQ(s.stats.scans, 2u);
  EXPECT_EQ(s.scans_with_odometry, 1u);
  EXPECT_EQ(s.odometry_source, LogSummary::OdometrySource::kOdomMessages);
  EXPECT_EQ(s.odometry_poses, 2u);
  EXPECT_DOUBLE_EQ(s.odometry_path_m, 5.0);
  EXPECT_EQ(s.odometry_max_x_m, 3.0);
  EXPECT_EQ(s.odometry_max_y_m, 4.0);
  EXPECT_EQ(s.scans_by_beam_count.at(2), 1u);
  EXPECT_EQ(s.scans_by_beam_count.at(3), 1u);
  EXPECT_EQ(s.stats.no_return_readings, 1u);  // 9 m is beyond the native 8.18 m
  EXPECT_FALSE(s.has_timestamps);
  EXPECT_EQ(s.stats.comment_lines, 1u);
}

TEST(LogSummary, Loop5) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "dpslam/loop5.log";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const LogSummary s = SummarizeLog(path);
  EXPECT_EQ(s.stats.scans, 551u);
  ASSERT_EQ(s.scans_by_beam_count.size(), 1u);
  EXPECT_EQ(s.scans_by_beam_count.at(181), 551u);
  EXPECT_NEAR(s.min_fov_deg, 180.0, 1e-9);
  EXPECT_EQ(s.odometry_source, LogSummary::OdometrySource::kScans);
  EXPECT_GT(s.odometry_path_m, 55.0);
  EXPECT_LT(s.odometry_path_m, 58.0);
  // The README calls it a 16 m x 14 m loop: the odometry box is about that.
  EXPECT_NEAR(s.odometry_max_x_m - s.odometry_min_x_m, 17.1, 1.0);
  EXPECT_NEAR(s.odometry_max_y_m - s.odometry_min_y_m, 15.4, 1.0);
  EXPECT_FALSE(s.has_timestamps);
}

TEST(LogSummary, Aces) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "carmen/aces-corrected.log.gz";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const LogSummary s = SummarizeLog(path);
  EXPECT_TRUE(s.gzipped);
  EXPECT_EQ(s.stats.message_counts.at("FLASER"), 440u);
  EXPECT_EQ(s.scans_by_beam_count.at(180), 440u);
  EXPECT_EQ(s.stats.skipped_counts.at("NEFF"), 440u);
  EXPECT_NEAR(s.min_fov_deg, 179.0, 1e-9);
  EXPECT_EQ(s.max_max_range_m, kDefaultFlaserMaxRange_m);
  ASSERT_TRUE(s.has_timestamps);
  EXPECT_NEAR(s.first_timestamp_s, 0.110201, 1e-9);
  EXPECT_NEAR(s.duration_s(), 1365.52, 0.01);
}

}  // namespace
}  // namespace dpslam
