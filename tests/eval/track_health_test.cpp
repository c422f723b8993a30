// The lost-track detector (dpeval/track_health.hpp): constructed series with a collapse, a long
// collapse and an error jump fire at the right time; healthy series and brief collapses that
// recover stay silent; and the library filter on the synthetic log with a false odometry jump
// is caught at the jump without recovery and passes with it.

#include "dpeval/track_health.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "dpslam/filter/flat_filter.hpp"
#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpeval {
namespace {

// A healthy level: `n` iterations at 5 Hz, best log weight -35 +- 8, 20 to 28 distinct of 30,
// 30 to 60 of 300 proposals surviving; iteration 0 initialises (no proposals).
FilterLevel HealthyLevel(std::size_t n) {
  FilterLevel level;
  level.particles = 30;
  level.samples = 300;
  for (std::size_t i = 0; i < n; ++i) {
    FilterIteration it;
    it.iteration = i;
    it.first_scan = it.scan = 2 * i;
    it.time_s = 0.2 * static_cast<double>(i);
    it.proposals = i == 0 ? 0 : 300;
    it.after_cheap = 80 + i % 17;
    it.after_full = 30 + (i * 7) % 31;
    it.kept_distinct = 20 + i % 9;
    it.best_log_weight = -35.0 + 8.0 * std::sin(0.7 * static_cast<double>(i));
    level.iterations.push_back(it);
  }
  return level;
}

// Sets iterations [at, at + weights.size()) to the weights given, one distinct particle and one
// survivor at the first.
void Collapse(FilterLevel& level, std::size_t at, const std::vector<double>& weights) {
  for (std::size_t k = 0; k < weights.size(); ++k)
    level.iterations[at + k].best_log_weight = weights[k];
  level.iterations[at].kept_distinct = 1;
  level.iterations[at].after_full = 1;
}

std::vector<PoseErrorSample> Errors(std::size_t n, double rise_at_s, double rise_per_s) {
  std::vector<PoseErrorSample> errors;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.2 * static_cast<double>(i);
    const double e = 0.02 + 0.005 * std::sin(static_cast<double>(i)) +
                     (t > rise_at_s ? rise_per_s * (t - rise_at_s) : 0.0);
    errors.push_back({t, e, 0.0});
  }
  return errors;
}

TEST(TrackHealthTest, HealthySeriesIsSilent) {
  const FilterLevel level = HealthyLevel(300);
  EXPECT_TRUE(FindCollapseEpisodes(level, 0).empty());
  const TrackHealth without_truth = AssessTrackHealth({&level, 1}, {});
  EXPECT_FALSE(without_truth.lost);
  EXPECT_FALSE(without_truth.truth_used);
  const std::vector<PoseErrorSample> errors = Errors(300, 1e9, 0.0);
  const TrackHealth with_truth = AssessTrackHealth({&level, 1}, errors);
  EXPECT_TRUE(with_truth.truth_used);
  EXPECT_FALSE(with_truth.lost);
  EXPECT_FALSE(with_truth.error_jump);
}

TEST(TrackHealthTest, BriefCollapseIsAnEpisodeButNoLoss) {
  FilterLevel level = HealthyLevel(300);
  Collapse(level, 100, {-411.0, -342.0, -290.0, -221.0, -209.0, -173.0});  // stress_bump's
  const std::vector<CollapseEpisode> episodes = FindCollapseEpisodes(level, 3);
  ASSERT_EQ(episodes.size(), 1u);
  const CollapseEpisode& e = episodes[0];
  EXPECT_EQ(e.level, 3u);
  EXPECT_EQ(e.first, 100u);
  EXPECT_EQ(e.last, 105u);
  EXPECT_DOUBLE_EQ(e.start_time_s, 20.0);
  EXPECT_EQ(e.first_scan, 200u);
  EXPECT_DOUBLE_EQ(e.worst_log_weight, -411.0);
  EXPECT_NEAR(e.reference_log_weight, -35.0, 8.0);
  EXPECT_EQ(e.fewest_distinct, 1u);
  EXPECT_EQ(e.fewest_survivors, 1u);
  EXPECT_EQ(e.survivors_of, 300u);
  EXPECT_EQ(e.collapsed_iterations, 6u);
  EXPECT_GE(e.distinct_before, 20u);
  EXPECT_FALSE(e.long_collapse);
  EXPECT_FALSE(AssessTrackHealth({&level, 1}, {}).lost);
  // With the truth: the error stayed low, so the track held.
  const std::vector<PoseErrorSample> errors = Errors(300, 1e9, 0.0);
  const TrackHealth health = AssessTrackHealth({&level, 1}, errors);
  EXPECT_FALSE(health.lost);
  EXPECT_EQ(health.episodes.size(), 1u);
}

TEST(TrackHealthTest, LongCollapseIsALossAtItsStart) {
  FilterLevel level = HealthyLevel(300);
  std::vector<double> decay;  // -386 sinking back to -75 over 25 iterations (stress_bump's)
  for (int k = 0; k < 25; ++k) decay.push_back(-386.0 * std::pow(0.935, k));
  Collapse(level, 150, decay);
  const TrackHealth health = AssessTrackHealth({&level, 1}, {});
  ASSERT_TRUE(health.lost);
  ASSERT_TRUE(health.cause);
  EXPECT_DOUBLE_EQ(*health.lost_at_s, 30.0);
  const CollapseEpisode& e = health.episodes[*health.cause];
  EXPECT_TRUE(e.long_collapse);
  EXPECT_GE(e.collapsed_iterations, 10u);
  EXPECT_EQ(e.first, 150u);
}

TEST(TrackHealthTest, ErrorJumpDatesTheLossAtTheEpisodeBeforeIt) {
  FilterLevel level = HealthyLevel(400);
  Collapse(level, 50, {-400.0});                   // at 10 s: survived
  Collapse(level, 150, {-386.0, -242.0, -183.0});  // at 30 s: the error rises after it
  const std::vector<PoseErrorSample> errors = Errors(400, 30.0, 0.03);  // 0.3 m in 10 s
  const std::optional<ErrorJump> jump = FindErrorJump(errors);
  ASSERT_TRUE(jump);
  // Where the error left the band of 0.025 m above the window's low (about 0.015 m): the rise
  // of 0.03 m/s from 30 s above a 0.02 m base crosses 0.04 m near 30.67 s.
  EXPECT_GE(jump->rise_start_s, 30.0);
  EXPECT_LE(jump->rise_start_s, 31.0);
  EXPECT_NEAR(jump->time_s, 38.3, 1.0);
  EXPECT_GE(jump->error_after_m - jump->error_before_m, 0.25);
  const TrackHealth health = AssessTrackHealth({&level, 1}, errors);
  EXPECT_TRUE(health.lost);
  ASSERT_EQ(health.episodes.size(), 2u);
  ASSERT_TRUE(health.cause);
  EXPECT_EQ(*health.cause, 1u);
  EXPECT_DOUBLE_EQ(*health.lost_at_s, 30.0);
  // Without the filter's signs the loss is dated at the start of the rise.
  const FilterLevel quiet = HealthyLevel(400);
  const TrackHealth unexplained = AssessTrackHealth({&quiet, 1}, errors);
  EXPECT_TRUE(unexplained.lost);
  EXPECT_FALSE(unexplained.cause);
  EXPECT_DOUBLE_EQ(*unexplained.lost_at_s, jump->rise_start_s);
  // The truth overrules the filter: a long collapse with a flat error is a collapse survived.
  FilterLevel long_collapse = HealthyLevel(400);
  Collapse(long_collapse, 150, std::vector<double>(20, -300.0));
  EXPECT_TRUE(AssessTrackHealth({&long_collapse, 1}, {}).lost);
  EXPECT_FALSE(AssessTrackHealth({&long_collapse, 1}, Errors(400, 1e9, 0.0)).lost);
}

// A run starts at the truth (error 0 in its first sample) and then hovers a little above it:
// the rise is dated where the error left that level, not at the run's first sample, which is
// the window's least error (stress_encoder_spike seed 173 under other filter draws read "LOST
// TRACK at 0.0 s" for a slide that began at 7 s).
TEST(TrackHealthTest, RiseStartsWhereTheErrorLeftItsLowNotAtTheLowestSample) {
  std::vector<PoseErrorSample> errors = Errors(300, 7.0, 0.1);
  errors.front().position_error_m = 0.0;
  const std::optional<ErrorJump> jump = FindErrorJump(errors);
  ASSERT_TRUE(jump);
  EXPECT_DOUBLE_EQ(jump->error_before_m, 0.0);
  EXPECT_NEAR(jump->time_s, 9.3, 0.2);  // 0.25 m above 0 at about 7 + 0.23 / 0.1 s
  // Left the band up to 0.025 m at about 7 + (0.025 - 0.02) / 0.1 = 7.05 s.
  EXPECT_GE(jump->rise_start_s, 6.8);
  EXPECT_LE(jump->rise_start_s, 7.2);
  const FilterLevel quiet = HealthyLevel(300);
  EXPECT_DOUBLE_EQ(*AssessTrackHealth({&quiet, 1}, errors).lost_at_s, jump->rise_start_s);
}

TEST(TrackHealthTest, NothingBeforeAFullWindowAndSlowErrorGrowthIsNoJump) {
  FilterLevel level = HealthyLevel(100);
  Collapse(level, 10, std::vector<double>(15, -500.0));  // window of 20 not full before 21
  const std::vector<CollapseEpisode> episodes = FindCollapseEpisodes(level, 0);
  for (const CollapseEpisode& e : episodes) EXPECT_GE(e.first, 21u);
  // 0.02 m/s for 10 s is 0.2 m: under the 0.25 m jump, however long it lasts.
  EXPECT_FALSE(FindErrorJump(Errors(2000, 10.0, 0.02)));
  // A spike of 0.4 m for 1 s that the filter corrects is no jump; the same for 6 s is.
  for (const double spike_s : {1.0, 6.0}) {
    std::vector<PoseErrorSample> errors = Errors(300, 1e9, 0.0);
    for (PoseErrorSample& e : errors) {
      if (e.timestamp_s >= 20.0 && e.timestamp_s < 20.0 + spike_s) e.position_error_m += 0.4;
    }
    EXPECT_EQ(FindErrorJump(errors).has_value(), spike_s > 5.0) << spike_s;
  }
}

TEST(TrackHealthTest, TwoLevelsInterleaveByTime) {
  FilterLevel low = HealthyLevel(300), high = HealthyLevel(150);
  low.name = "low";
  high.name = "high";
  for (FilterIteration& it : high.iterations) it.time_s *= 2.0;
  Collapse(low, 200, {-400.0});  // 40 s
  Collapse(high, 50, {-400.0});  // 20 s
  const FilterLevel levels[] = {low, high};
  const TrackHealth health = AssessTrackHealth(levels, {});
  ASSERT_EQ(health.episodes.size(), 2u);
  EXPECT_EQ(health.episodes[0].level, 1u);
  EXPECT_EQ(health.episodes[1].level, 0u);
}

TEST(TrackHealthTest, BadOptionsNameTheField) {
  TrackHealthOptions o;
  o.window = 0;
  EXPECT_THROW(CheckTrackHealthOptions(o), std::invalid_argument);
  o = {};
  o.hold_ratio = 4.0;  // above onset_ratio
  try {
    CheckTrackHealthOptions(o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hold_ratio"), std::string::npos);
  }
  o = {};
  o.error_jump_m = 0.0;
  EXPECT_THROW(CheckTrackHealthOptions(o), std::invalid_argument);
}

// The library filter over the synthetic log with a false odometry jump at scan `jump_at`.
struct SyntheticRun {
  FilterLevel level;
  std::vector<PoseErrorSample> errors;
  double jump_time_s = 0.0;
};

SyntheticRun RunSynthetic(bool recovery) {
  dpslam::testing::SyntheticLogOptions log_options;
  log_options.scans = 45;
  const auto log = dpslam::testing::MakeSyntheticLog(log_options);
  const std::size_t jump_at = 25;
  const std::vector<dpslam::LaserScan> scans =
      dpslam::testing::WithOdometryJump(log.scans, jump_at, dpslam::Pose2{0.0, 0.2, 0.15});
  dpslam::SlamOptions options = dpslam::testing::EquivalenceOptions(10, 100, 3);
  options.motion = dpslam::testing::TightMotionModel();
  // Recovery alone: the scan-matched proposals follow this jump too (scan_matcher_test.cpp).
  options.motion.scan_match_share = 0.0;
  if (recovery) {
    options.filter.recovery_drop = 50.0;
    options.filter.recovery_window = 5;
  }
  dpslam::FlatFilter filter(options);
  SyntheticRun run;
  run.level.particles = 10;
  for (const dpslam::LaserScan& scan : scans) {
    if (const auto s = filter.ProcessScan(scan)) {
      FilterIteration it;
      it.iteration = s->iteration;
      it.first_scan = it.scan = s->scan_index;
      it.time_s = scan.stamp.ipc_timestamp_s;
      it.proposals = s->proposals;
      it.recovery_proposals = s->recovery_proposals;
      it.after_cheap = s->after_cheap;
      it.after_full = s->after_full;
      it.kept_distinct = s->kept_distinct;
      it.best_log_weight = s->best_log_weight;
      run.level.iterations.push_back(it);
    }
  }
  const std::vector<dpslam::Pose2> poses = filter.EstimatedPoses();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const double t = scans[i].stamp.ipc_timestamp_s;
    const double heading = dpslam::AngleDifference(poses[i].theta, log.truth[i].theta);
    run.errors.push_back(
        {t, std::hypot(poses[i].x - log.truth[i].x, poses[i].y - log.truth[i].y), heading});
  }
  run.jump_time_s = scans[jump_at].stamp.ipc_timestamp_s;
  return run;
}

TEST(TrackHealthTest, CatchesTheSyntheticOdometryJumpWithoutRecoveryOnly) {
  TrackHealthOptions options;
  options.window = 10;          // the synthetic log is short: 45 scans, the jump at 25 ...
  options.error_jump_m = 0.05;  // ... of 0.2 m, which the filter follows by about 0.08 m
  const SyntheticRun lost = RunSynthetic(false);
  const std::vector<CollapseEpisode> episodes = FindCollapseEpisodes(lost.level, 0, options);
  ASSERT_FALSE(episodes.empty());
  EXPECT_DOUBLE_EQ(episodes.front().start_time_s, lost.jump_time_s);
  EXPECT_TRUE(episodes.front().long_collapse);
  const TrackHealth filter_only = AssessTrackHealth({&lost.level, 1}, {}, options);
  EXPECT_TRUE(filter_only.lost);
  ASSERT_TRUE(filter_only.lost_at_s);
  EXPECT_DOUBLE_EQ(*filter_only.lost_at_s, lost.jump_time_s);
  const TrackHealth health = AssessTrackHealth({&lost.level, 1}, lost.errors, options);
  EXPECT_TRUE(health.lost);
  ASSERT_TRUE(health.lost_at_s);
  EXPECT_DOUBLE_EQ(*health.lost_at_s, lost.jump_time_s);

  const SyntheticRun held = RunSynthetic(true);
  EXPECT_FALSE(AssessTrackHealth({&held.level, 1}, {}, options).lost);
  EXPECT_FALSE(AssessTrackHealth({&held.level, 1}, held.errors, options).lost);
}

}  // namespace
}  // namespace dpeval
