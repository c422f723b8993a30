// Recovery from a collapsed scan match (FilterOptions::recovery_drop): the detector's rule, and
// the filter following a false odometry jump on the synthetic log only when recovery is on.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/filter/flat_filter.hpp"
#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

TEST(CollapseDetectorTest, FiresBelowTheWindowMedianMinusTheDrop) {
  CollapseDetector detector(/*recovery_drop=*/50.0, /*recovery_window=*/5);
  const double recent[] = {-30.0, -40.0, -35.0, -90.0, -20.0};  // median -35
  for (int i = 0; i < 4; ++i) {
    detector.Record(recent[i]);
    EXPECT_FALSE(detector.Collapsed(-1000.0)) << "window not full after " << i + 1;
  }
  detector.Record(recent[4]);
  EXPECT_FALSE(detector.Collapsed(-85.0));  // 50 below -35 is -85: not below it
  EXPECT_TRUE(detector.Collapsed(-85.5));
  // The window slides: after five iterations at -200 the median is -200.
  for (int i = 0; i < 5; ++i) detector.Record(-200.0);
  EXPECT_FALSE(detector.Collapsed(-240.0));
  EXPECT_TRUE(detector.Collapsed(-251.0));
}

TEST(CollapseDetectorTest, ZeroDropNeverFires) {
  CollapseDetector detector(/*recovery_drop=*/0.0, /*recovery_window=*/20);  // the released code
  for (int i = 0; i < 50; ++i) detector.Record(-10.0);
  EXPECT_FALSE(detector.Collapsed(-1e9));
}

// Position errors of the library filter on the synthetic log with a false odometry jump of
// 0.2 m sideways and 0.15 rad at scan kJumpScan: at that scan and at the last one.
constexpr std::size_t kJumpScan = 15;
struct JumpErrors {
  double at_jump = 0.0;
  double final = 0.0;
  std::size_t recoveries = 0;
};

JumpErrors ErrorsAfterJump(bool recovery) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 30 : 45;
  const auto log = testing::MakeSyntheticLog(log_options);
  const std::vector<LaserScan> scans =
      testing::WithOdometryJump(log.scans, kJumpScan, Pose2{0.0, 0.2, 0.15});
  SlamOptions options = testing::EquivalenceOptions(10, 100, 3);
  options.motion = testing::TightMotionModel();
  if (recovery) {
    options.filter.recovery_drop = 50.0;
    options.filter.recovery_window = 5;
  }
  FlatFilter filter(options);
  JumpErrors errors;
  for (const LaserScan& scan : scans) {
    if (const auto stats = filter.ProcessScan(scan); stats && stats->recovery_proposals > 0) {
      ++errors.recoveries;
    }
  }
  const std::vector<Pose2> poses = filter.EstimatedPoses();
  auto error = [&](std::size_t i) {
    return std::hypot(poses[i].x - log.truth[i].x, poses[i].y - log.truth[i].y);
  };
  errors.at_jump = error(kJumpScan);
  errors.final = error(poses.size() - 1);
  return errors;
}

// Without recovery the tight model cannot follow the jump: the estimate takes in most of the
// 0.2 m at the jump (and a map built from there only slowly pulls it back); with recovery the
// wide proposals follow the true motion at once.
TEST(FilterRecoveryTest, FollowsAFalseOdometryJumpOnlyWithRecovery) {
  const JumpErrors without = ErrorsAfterJump(false);
  const JumpErrors with = ErrorsAfterJump(true);
  EXPECT_EQ(without.recoveries, 0u);
  EXPECT_GE(with.recoveries, 1u);
  EXPECT_GT(without.at_jump, 0.1) << "without recovery the jump lands in the estimate";
  EXPECT_LT(with.at_jump, 0.06) << "with recovery";
  EXPECT_LT(with.final, 0.05) << "with recovery";
}

}  // namespace
}  // namespace dpslam
