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
  // No PARAM robot_front_laser_max: 81.91 m is assumed, and 620 readings of exactly 50 m, the
  // largest return, stand out (the next value below, 43.81 m, occurs 10 times).
  EXPECT_EQ(s.scans_with_assumed_max_range, 440u);
  ASSERT_TRUE(s.likely_no_return.has_value());
  EXPECT_EQ(s.likely_no_return->range_m, 50.0);
  EXPECT_EQ(s.likely_no_return->readings, 620u);
  EXPECT_EQ(CountScanLines(path), 440u);
}

TEST(LogSummary, Loop5AssumesTheNativeMaxRangeAndHasNoPile) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "dpslam/loop5.log";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const LogSummary s = SummarizeLog(path);
  EXPECT_EQ(s.scans_with_assumed_max_range, 551u);
  EXPECT_FALSE(s.likely_no_return.has_value());  // its no-return readings are >= 8.18 m
  EXPECT_EQ(CountScanLines(path), 551u);
}

class LogTextTest : public ::testing::Test {
 protected:
  void TearDown() override { fs::remove(path_); }
  LogSummary Summarize(const std::string& text) {
    std::ofstream(path_) << text;
    return SummarizeLog(path_);
  }
  fs::path path_ =
      fs::temp_directory_path() / ("dpslam_summary_text_" + std::to_string(::getpid()) + ".clf");
};

// `n` FLASER lines of three beams, `far` m, 1 m and `near` m, stamped from `first_stamp_s` on.
std::string FlaserLines(int n, const std::string& far, const std::string& near,
                        int first_stamp_s = 1) {
  std::string text;
  for (int i = 0; i < n; ++i) {
    const std::string stamp = std::to_string(first_stamp_s + i);
    text += "FLASER 3 " + far + " 1 " + near + " 0 0 0 0 0 0 " + stamp + " host " + stamp + "\n";
  }
  return text;
}

TEST_F(LogTextTest, AStatedMaxRangeIsNotAssumed) {
  const LogSummary s =
      Summarize("PARAM robot_front_laser_max 20 host 0\n" + FlaserLines(3, "5", "2"));
  EXPECT_EQ(s.stats.scans, 3u);
  EXPECT_EQ(s.scans_with_assumed_max_range, 0u);
  EXPECT_FALSE(s.max_range_assumed());
  EXPECT_EQ(s.max_max_range_m, 20.0);
}

TEST_F(LogTextTest, ScansBeforeTheParamAreAssumed) {
  const LogSummary s =
      Summarize(FlaserLines(2, "5", "2") + "PARAM robot_front_laser_max 20 host 9\n" +
                FlaserLines(1, "5", "2"));
  EXPECT_EQ(s.scans_with_assumed_max_range, 2u);
}

TEST_F(LogTextTest, APileAtTheTopOfTheRangesIsALikelyNoReturn) {
  // 60 scans, each with one reading of exactly 30 m: a pile; 1 m and the varying near readings
  // lie far below the band of 27 to 30 m.
  std::string text;
  for (int i = 0; i < 60; ++i) {
    text += FlaserLines(1, "30", std::to_string(2.0 + 0.01 * i), i + 1);
  }
  const LogSummary s = Summarize(text);
  ASSERT_TRUE(s.likely_no_return.has_value());
  EXPECT_EQ(s.likely_no_return->range_m, 30.0);
  EXPECT_EQ(s.likely_no_return->readings, 60u);
}

TEST_F(LogTextTest, NoPileWhenTooFewOrNotStandingOut) {
  EXPECT_FALSE(Summarize(FlaserLines(LogSummary::kMinPileReadings - 1, "30", "2"))
                   .likely_no_return.has_value());
  // 60 readings at 30 m, but 29.5 m also 10 times: not 10 times more frequent than the rest.
  std::string text = FlaserLines(60, "30", "2") + FlaserLines(10, "29.5", "2", 61);
  EXPECT_FALSE(Summarize(text).likely_no_return.has_value());
  // Readings that are already no return (at the max range) are no pile.
  text = "PARAM robot_front_laser_max 30 host 0\n";
  for (int i = 0; i < 60; ++i) text += FlaserLines(1, "30", std::to_string(2.0 + 0.01 * i), i + 1);
  EXPECT_FALSE(Summarize(text).likely_no_return.has_value());
}

TEST_F(LogTextTest, TheQuickScanCountMatchesTheReader) {
  const std::string text =
      "# comment FLASER 3 1 1 1\n\nPARAM robot_front_laser_max 20 host 0\n" +
      FlaserLines(4, "5", "2") +
      "ODOM 0 0 0 0 0 0 5 host 5\n"
      "  FLASER 1 2 0 0 0 0 0 0 6 host 6\n"
      "ROBOTLASER1 0 -1.5708 3.14159 1.5708 20 0.01 0 2 1 1 0 0 0 0 0 0 0 0 0 0 0 0 7 host 7\n"
      "NEFF 1 2 3 host 8\n";
  const LogSummary s = Summarize(text);
  EXPECT_EQ(s.stats.scans, 6u);
  EXPECT_EQ(CountScanLines(path_), s.stats.scans);
}

TEST(LogSummary, QuickCountOfAMissingFileIsZero) {
  EXPECT_EQ(CountScanLines("/nonexistent/dpslam.log"), 0u);
}

}  // namespace
}  // namespace dpslam
