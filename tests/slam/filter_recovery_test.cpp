// Recovery from a collapsed scan match (FilterOptions::recovery_drop): the detector's rule, and
// the filter following a false odometry jump on the synthetic log only when recovery is on.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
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

// Final position error of the library filter (filter seed `seed`) on the 45 scans of the
// synthetic log with a false odometry jump of 0.2 m sideways and 0.15 rad at scan 15. The same
// length under the sanitizers: without recovery the error keeps growing after the jump, and
// the bounds below are for scan 45 (at 30 scans the mean without recovery is 0.09 m).
double FinalErrorAfterJump(bool recovery, std::uint64_t seed, std::size_t* recoveries) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = 45;
  const auto log = testing::MakeSyntheticLog(log_options);
  const std::vector<LaserScan> scans =
      testing::WithOdometryJump(log.scans, 15, Pose2{0.0, 0.2, 0.15});
  SlamOptions options = testing::EquivalenceOptions(10, 100, seed);
  options.motion = testing::TightMotionModel();
  // Recovery alone: the scan-matched proposals follow this jump too (scan_matcher_test.cpp).
  options.motion.scan_match_share = 0.0;
  if (recovery) {
    options.filter.recovery_drop = 50.0;
    options.filter.recovery_window = 5;
  }
  FlatFilter filter(options);
  for (const LaserScan& scan : scans) {
    if (const auto stats = filter.ProcessScan(scan); stats && stats->recovery_proposals > 0) {
      ++*recoveries;
    }
  }
  const Pose2 estimate = filter.EstimatedPoses().back();
  const Pose2 truth = log.truth.back();
  return std::hypot(estimate.x - truth.x, estimate.y - truth.y);
}

// Over four filter seeds: how far one run ends from the truth depends on its draws (at seeds
// 1-4 the error with recovery ranges over 0.025-0.074 m, without over 0.15-0.20 m), so the claim
// is about the mean, and each seed must end nearer with recovery than without.
TEST(FilterRecoveryTest, FollowsAFalseOdometryJumpOnlyWithRecovery) {
  constexpr int kSeeds = 4;
  double without_sum = 0.0, with_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::size_t without_count = 0, with_count = 0;
    const double without = FinalErrorAfterJump(false, seed, &without_count);
    const double with = FinalErrorAfterJump(true, seed, &with_count);
    EXPECT_EQ(without_count, 0u) << "seed " << seed;
    EXPECT_GE(with_count, 1u) << "seed " << seed;
    EXPECT_LT(with, without) << "seed " << seed;
    without_sum += without;
    with_sum += with;
  }
  EXPECT_LT(with_sum / kSeeds, 0.05) << "with recovery";
  EXPECT_GT(without_sum / kSeeds, 0.1) << "without recovery the jump stays in the estimate";
}

}  // namespace
}  // namespace dpslam
