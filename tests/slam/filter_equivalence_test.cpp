// The test that proves the data structure right (DESIGN.md section 5): with the same seed, the
// library filter (ancestry tree + observation cache) and the reference filter (a full map copy
// per particle) give identical proposals, weights, resampling choices, poses and cell
// statistics at every iteration. Doubles are compared with EXPECT_EQ, not NEAR.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <string>
#include <vector>

#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

using testing::EquivalenceCase;
using testing::EquivalenceOptions;
using testing::RunEquivalence;

class SyntheticEquivalence : public ::testing::TestWithParam<EquivalenceCase> {};

TEST_P(SyntheticEquivalence, LibraryMatchesReference) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 8 : (GetParam().particles >= 50 ? 20 : 40);
  const auto log = testing::MakeSyntheticLog(log_options);
  std::size_t max_kept = 0;
  RunEquivalence(log.scans,
                 EquivalenceOptions(GetParam().particles, GetParam().samples, GetParam().seed),
                 &max_kept);
  // More than one particle kept: the run exercised branching, deletion and merging.
  if (GetParam().particles > 1) {
    EXPECT_GT(max_kept, 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, SyntheticEquivalence,
                         ::testing::Values(EquivalenceCase{1, 10, 1}, EquivalenceCase{1, 10, 2},
                                           EquivalenceCase{5, 50, 1}, EquivalenceCase{5, 50, 2},
                                           EquivalenceCase{5, 20, 3}, EquivalenceCase{50, 60, 1},
                                           EquivalenceCase{50, 80, 2}),
                         testing::CaseTestName);

// The non-default model choices run through the same shared code in both filters: the
// released code's exit scoring and the outlier mixture of the motion model.
TEST(SyntheticEquivalenceModels, ExitScoringAndOutlierMixtureMatchTheReference) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 8 : 30;
  const auto log = testing::MakeSyntheticLog(log_options);
  SlamOptions exit_scoring = EquivalenceOptions(5, 50, 5);
  exit_scoring.laser.score_at_cell_exit = true;
  RunEquivalence(log.scans, exit_scoring);
  SlamOptions mixture = EquivalenceOptions(5, 50, 6);
  mixture.motion.outlier_share = 0.25;
  std::size_t max_kept = 0;
  RunEquivalence(log.scans, mixture, &max_kept);
  EXPECT_GT(max_kept, 1u);
}

// The synthetic log of `scans` scans whose odometry jumps at scan 15 by 0.2 m sideways and
// 0.15 rad, a false jump the scans do not make (the two tests below).
std::vector<LaserScan> LogWithFalseJump(std::size_t scans) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = scans;
  return testing::WithOdometryJump(testing::MakeSyntheticLog(log_options).scans, 15,
                                   Pose2{0.0, 0.2, 0.15});
}

// Recovery (FilterOptions::recovery_drop) goes through the same shared steps in both filters:
// the collapse is seen at the same iteration and the wide proposals are scored alike.
TEST(SyntheticEquivalenceModels, RecoveryAfterABumpMatchesTheReference) {
  const auto scans = LogWithFalseJump(testing::kSanitizerBuild ? 20 : 40);
  SlamOptions options = EquivalenceOptions(5, 50, 7);
  options.motion = testing::TightMotionModel();
  options.filter.recovery_drop = 50.0;
  options.filter.recovery_window = 5;
  options.filter.recovery_factor = 2;
  // Without the scan-matched proposals, which follow this jump before the match collapses.
  options.motion.scan_match_share = 0.0;
  std::size_t recoveries = 0;
  RunEquivalence(scans, options, nullptr, &recoveries);
  EXPECT_GE(recoveries, 1u);
}

// The scan-matched proposals (MotionModelOptions::scan_match_share, on by default) follow the
// same false jump in both filters alike: the mixture's draws and their importance factors.
TEST(SyntheticEquivalenceModels, ScanMatchedProposalsAfterAJumpMatchTheReference) {
  const auto scans = LogWithFalseJump(testing::kSanitizerBuild ? 18 : 30);
  SlamOptions options = EquivalenceOptions(5, 50, 8);
  options.motion = testing::TightMotionModel();
  ASSERT_GT(options.motion.scan_match_share, 0.0);
  RunEquivalence(scans, options);
  FlatFilter filter(options);
  std::size_t matched = 0;
  for (const LaserScan& scan : scans) {
    if (const auto stats = filter.ProcessScan(scan); stats && stats->scan_matched) ++matched;
  }
  EXPECT_GE(matched, 1u);
}

// A log that states its laser mounting (0.25 m, as the simulator writes) while the options keep
// the 0.40 m fallback: both filters use the log's mounting, and the library tracks the robot.
TEST(SyntheticEquivalenceMounting, LogMountingIsUsedByBothFilters) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 8 : 30;
  log_options.laser_x_m = 0.25;
  log_options.state_mounting = true;
  const auto log = testing::MakeSyntheticLog(log_options);
  const SlamOptions options = EquivalenceOptions(5, 50, 4);
  ASSERT_EQ(options.laser.laser_x_m, 0.40);
  RunEquivalence(log.scans, options);

  // With the mounting forced to the wrong 0.40 m the first scan's map differs: the wall ahead
  // is mapped 0.15 m further away.
  SlamOptions forced = options;
  forced.laser.mounting_from_log = false;
  FlatFilter from_log(options);
  FlatFilter from_config(forced);
  from_log.ProcessScan(log.scans[0]);
  from_config.ProcessScan(log.scans[0]);
  const auto hit_cells = [](const FlatFilter& filter) {
    std::vector<std::pair<int, int>> cells;
    filter.Map().ForEachCellOfLineage(filter.ParticleNodes()[0],
                                      [&](int cx, int cy, const CellStats& stats) {
                                        if (stats.hits > 0.0) cells.emplace_back(cx, cy);
                                      });
    std::sort(cells.begin(), cells.end());
    return cells;
  };
  EXPECT_NE(hit_cells(from_log), hit_cells(from_config));
}

}  // namespace
}  // namespace dpslam
