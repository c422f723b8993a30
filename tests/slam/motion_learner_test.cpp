// MotionLearner: the model a run starts from, the EM step's fit of a known bias, its floors and
// bounds, the hierarchical filter's segments, and the filters learning deterministically.

#include "dpslam/filter/motion_learner.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/hierarchical_filter.hpp"
#include "dpslam/filter/slam_filter.hpp"
#include "dpslam/random.hpp"
#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

constexpr double kCellsPerM = 35.0;

// A robot whose travel is `distance_factor` x and turn `turn_factor` x what its odometry says,
// with Gaussian noise of `noise` x each increment: the odometry increments and the true path.
struct BiasedRobot {
  std::vector<OdometryIncrement> odometry;
  std::vector<Pose2> path;  // one pose more than increments
};
BiasedRobot MakeBiasedRobot(std::size_t steps, double distance_factor, double turn_factor,
                            double noise, std::uint64_t seed) {
  Random rng(seed);
  BiasedRobot robot;
  robot.path.push_back({1.0, 2.0, 0.3});
  for (std::size_t i = 0; i < steps; ++i) {
    // Gated steps: 5-20 cm of travel, turns up to 0.3 rad either way, some turns in place.
    const double d = (i % 7 == 3 ? 0.2 : 1.75 + 5.25 * rng.Uniform01());
    const double t = (rng.Uniform01() - 0.5) * (i % 5 == 0 ? 0.6 : 0.1);
    robot.odometry.push_back({d, t});
    const MotionSample motion{noise * d * rng.Gaussian(),
                              distance_factor * d + noise * d * rng.Gaussian(),
                              turn_factor * t + noise * std::fabs(t) * rng.Gaussian()};
    robot.path.push_back(ApplyMotion(robot.path.back(), motion, kCellsPerM));
  }
  return robot;
}

SlamOptions LearningOptions() {
  SlamOptions options;
  options.motion.prior = MotionPrior::kUnbiased;  // learn.enabled auto: learns
  return options;
}

// Feeds every step and learns when due, as the flat filter does with its best path.
void FeedAsFlatFilter(MotionLearner& learner, const BiasedRobot& robot) {
  for (std::size_t i = 0; i < robot.odometry.size(); ++i) {
    learner.AddStep(robot.odometry[i]);
    if (learner.Due()) {
      learner.Learn(std::vector<Pose2>(robot.path.begin(), robot.path.begin() + i + 2));
    }
  }
}

TEST(MotionLearnerTest, StartsFromTheLogFormatsModel) {
  const SlamOptions defaults;
  const ResolvedMotionModel native = ResolveMotionModel(defaults.motion, LaserMessageKind::kNative);
  EXPECT_EQ(native.model.mean_d_d, DukeMotionModel().mean_d_d);
  EXPECT_EQ(native.model.mean_t_t, DukeMotionModel().mean_t_t);
  EXPECT_FALSE(native.learn);
  const ResolvedMotionModel carmen = ResolveMotionModel(defaults.motion, LaserMessageKind::kFlaser);
  EXPECT_EQ(carmen.source, "unbiased");
  EXPECT_EQ(carmen.model.mean_d_d, 1.0);
  EXPECT_EQ(carmen.model.mean_t_t, 1.0);
  EXPECT_EQ(carmen.model.mean_c_t, 0.0);
  EXPECT_TRUE(carmen.learn);
  MotionModelOptions given = testing::TightMotionModel();
  EXPECT_FALSE(ResolveMotionModel(given, LaserMessageKind::kFlaser).learn);
  EXPECT_EQ(ResolveMotionModel(given, LaserMessageKind::kNative).model.sigma_d_d, 0.06);
  given.learn.enabled = LearnMode::kOn;
  EXPECT_TRUE(ResolveMotionModel(given, LaserMessageKind::kNative).learn);
}

// Issue 11: the learner recovers a known bias (5 % more travel, 3 % less turn than the odometry
// says) to within a tenth of it.
TEST(MotionLearnerTest, RecoversAKnownBiasToATenth) {
  const BiasedRobot robot = MakeBiasedRobot(1000, 1.05, 0.97, 0.005, 3);
  MotionLearner learner(LearningOptions(), LaserMessageKind::kFlaser);
  FeedAsFlatFilter(learner, robot);
  ASSERT_EQ(learner.updates().size(), 1000u / 20u);
  const MotionModelOptions& m = learner.model();
  EXPECT_NEAR(m.mean_d_d, 1.05, 0.005);
  EXPECT_NEAR(m.mean_t_t, 0.97, 0.003);
  EXPECT_NEAR(m.mean_c_d, 0.0, 0.005);
  EXPECT_NEAR(m.mean_t_d, 0.0, 0.003 / kCellsPerM);
  // The deviations came down from the wide start toward the robot's 0.5 %.
  EXPECT_LT(m.sigma_d_d, MotionModelOptions{}.sigma_d_d);
  EXPECT_EQ(learner.updates().back().pairs, 200u);
}

TEST(MotionLearnerTest, NoDeviationFallsBelowItsFloor) {
  // A robot without noise: the fit wants every deviation at zero.
  const BiasedRobot robot = MakeBiasedRobot(600, 1.0, 1.0, 0.0, 5);
  SlamOptions options = LearningOptions();
  MotionLearner learner(options, LaserMessageKind::kFlaser);
  const MotionModelOptions start = learner.model();
  std::size_t seen = 0;
  for (std::size_t i = 0; i < robot.odometry.size(); ++i) {
    learner.AddStep(robot.odometry[i]);
    if (!learner.Due()) continue;
    learner.Learn(std::vector<Pose2>(robot.path.begin(), robot.path.begin() + i + 2));
    for (double MotionModelOptions::*sigma : MotionModelDeviations()) {
      ASSERT_GE(learner.model().*sigma, options.motion.learn.min_sigma_share * (start.*sigma))
          << "update " << learner.updates().size();
    }
    ++seen;
  }
  ASSERT_EQ(seen, 30u);
  // ... and the floors are reached: the model went as tight as it may.
  EXPECT_NEAR(learner.model().min_sigma_t_rad, 0.25 * start.min_sigma_t_rad, 1e-6);
  EXPECT_NEAR(learner.model().sigma_d_d, 0.25 * start.sigma_d_d, 1e-6);
}

// min_rate_share limits the deviations that grow with the travel and the turn, min_sigma_share
// the floors: on the noise-free robot each goes as tight as its own limit lets it.
TEST(MotionLearnerTest, RateDeviationsAndFloorsHaveTheirOwnLimits) {
  const BiasedRobot robot = MakeBiasedRobot(600, 1.0, 1.0, 0.0, 5);
  SlamOptions options = LearningOptions();
  options.motion.learn.min_rate_share = 0.05;
  MotionLearner learner(options, LaserMessageKind::kFlaser);
  const MotionModelOptions start = learner.model();
  FeedAsFlatFilter(learner, robot);
  const MotionModelOptions& m = learner.model();
  EXPECT_NEAR(m.sigma_d_d, 0.05 * start.sigma_d_d, 1e-6);
  EXPECT_LT(m.sigma_d_d, 0.25 * start.sigma_d_d);
  EXPECT_GE(m.sigma_t_t, 0.05 * start.sigma_t_t);
  EXPECT_NEAR(m.min_sigma_t_rad, 0.25 * start.min_sigma_t_rad, 1e-6);
  EXPECT_NEAR(m.min_sigma_d_cells, 0.25 * start.min_sigma_d_cells, 1e-6);
  EXPECT_NEAR(m.min_sigma_c_cells, 0.25 * start.min_sigma_c_cells, 1e-6);
}

TEST(MotionLearnerTest, MeansStayWithinTheirBounds) {
  const BiasedRobot robot = MakeBiasedRobot(600, 1.6, 0.5, 0.02, 9);
  MotionLearner learner(LearningOptions(), LaserMessageKind::kFlaser);
  FeedAsFlatFilter(learner, robot);
  EXPECT_DOUBLE_EQ(learner.model().mean_d_d, 1.2);
  EXPECT_DOUBLE_EQ(learner.model().mean_t_t, 0.8);
}

// The refit of a whole pass (tools/cli/map_job.hpp, MapLog) keeps the means' bounds and the
// excitation rule, but takes the fit's deviations as they are: no floors, no ceiling.
TEST(MotionLearnerTest, TheRefitOfAWholePassKeepsTheMeanBoundsButNotTheDeviationLimits) {
  const SlamOptions options = LearningOptions();
  const MotionModelOptions start =
      ResolveMotionModel(options.motion, LaserMessageKind::kFlaser).model;
  MotionModelOptions before = start;
  before.mean_t_t = 0.97;
  MotionModelOptions fit = start;
  fit.mean_d_d = 1.5;  // beyond max_mean_change (0.2) of the start's 1.0
  fit.mean_t_t = 1.1;
  for (double MotionModelOptions::*sigma : MotionModelDeviations()) fit.*sigma = 1e-4;
  // Turning steps (5 rad and 8.6 m in all): every term is excited.
  const std::vector<MotionPair> turning(100, MotionPair{{3.0, 0.05}, {0.0, 3.0, 0.05}});
  const MotionModelOptions refit = LimitedLikeTheLearner(
      fit, fit, before, start, turning, options.motion.learn, kCellsPerM, 0.0,
      DeviationLimits::kNone);
  EXPECT_DOUBLE_EQ(refit.mean_d_d, 1.2);
  EXPECT_EQ(refit.mean_t_t, 1.1);
  for (double MotionModelOptions::*sigma : MotionModelDeviations()) {
    EXPECT_EQ(refit.*sigma, 1e-4);  // below the learner's floors (a quarter of the start's)
  }
  // The learner's own limits on the same fit: the deviations floored.
  const MotionModelOptions learned = LimitedLikeTheLearner(
      fit, fit, before, start, turning, options.motion.learn, kCellsPerM, 0.0,
      DeviationLimits::kFloorsAndCeiling);
  EXPECT_EQ(learned.min_sigma_t_rad, options.motion.learn.min_sigma_share * start.min_sigma_t_rad);
  // Straight steps: the turn terms keep the model the pass ended with.
  const std::vector<MotionPair> straight(100, MotionPair{{3.0, 0.0}, {0.0, 3.0, 0.0}});
  const MotionModelOptions straight_refit = LimitedLikeTheLearner(
      fit, fit, before, start, straight, options.motion.learn, kCellsPerM, 0.0,
      DeviationLimits::kNone);
  EXPECT_EQ(straight_refit.mean_t_t, 0.97);
  EXPECT_EQ(straight_refit.sigma_t_t, before.sigma_t_t);
  EXPECT_DOUBLE_EQ(straight_refit.mean_d_d, 1.2);
}

TEST(MotionLearnerTest, StraightDrivingLeavesTheTurnTermsAtThePrior) {
  // No turns at all: the data say nothing about the turn terms; the prior keeps them.
  BiasedRobot robot;
  robot.path.push_back({0, 0, 0});
  for (int i = 0; i < 400; ++i) {
    robot.odometry.push_back({3.5, 0.0});
    robot.path.push_back(ApplyMotion(robot.path.back(), {0.0, 3.5 * 1.05, 0.0}, kCellsPerM));
  }
  MotionLearner learner(LearningOptions(), LaserMessageKind::kFlaser);
  FeedAsFlatFilter(learner, robot);
  EXPECT_NEAR(learner.model().mean_d_d, 1.05, 0.005);
  EXPECT_DOUBLE_EQ(learner.model().mean_t_t, 1.0);
  EXPECT_DOUBLE_EQ(learner.model().mean_c_t, 0.0);
}

// Straight driving whose odometry reports small random turns (encoder noise) while the robot
// keeps its heading: a fit of the turn against that noise says 'the robot turns 0 x the
// odometry'; with the excitation rule the turn terms keep the prior until the robot turns.
BiasedRobot MakeStraightRobotWithTurnNoise(std::size_t steps, std::uint64_t seed) {
  Random rng(seed);
  BiasedRobot robot;
  robot.path.push_back({0, 0, 0});
  for (std::size_t i = 0; i < steps; ++i) {
    robot.odometry.push_back({3.5, 0.003 * rng.Gaussian()});
    robot.path.push_back(ApplyMotion(robot.path.back(), {0.0, 3.5, 0.0}, kCellsPerM));
  }
  return robot;
}

TEST(MotionLearnerTest, TurnNoiseOnStraightStepsLeavesTheTurnTermsAtThePrior) {
  const BiasedRobot robot = MakeStraightRobotWithTurnNoise(400, 4);
  MotionLearner learner(LearningOptions(), LaserMessageKind::kFlaser);
  FeedAsFlatFilter(learner, robot);
  ASSERT_EQ(learner.updates().size(), 20u);
  EXPECT_DOUBLE_EQ(learner.model().mean_t_t, 1.0);
  EXPECT_DOUBLE_EQ(learner.model().mean_d_t, 0.0);
  EXPECT_DOUBLE_EQ(learner.model().sigma_t_t, MotionModelOptions{}.sigma_t_t);
  EXPECT_NEAR(learner.model().mean_d_d, 1.0, 0.005);  // the travel is excited and fitted

  // The rule is what keeps them: without it the turn mean is pulled to its bound.
  SlamOptions unguarded = LearningOptions();
  unguarded.motion.learn.min_turn_rad = 0.0;
  MotionLearner fitted_to_noise(unguarded, LaserMessageKind::kFlaser);
  FeedAsFlatFilter(fitted_to_noise, robot);
  EXPECT_LT(fitted_to_noise.model().mean_t_t, 0.9);
}

// The hierarchical filter's scan level is fresh per segment: each segment's path starts with the
// previous segment's end (the replay) and settles into the window when it closes. The learner
// must see exactly the steps a single path would give.
TEST(MotionLearnerTest, SegmentsLearnAsOnePath) {
  const BiasedRobot robot = MakeBiasedRobot(500, 1.05, 0.97, 0.02, 4);
  MotionLearner whole(LearningOptions(), LaserMessageKind::kFlaser);
  FeedAsFlatFilter(whole, robot);
  MotionLearner segmented(LearningOptions(), LaserMessageKind::kFlaser);
  const std::size_t segment = 40;
  std::size_t segment_start = 0;  // path index of the segment's first pose
  for (std::size_t i = 0; i < robot.odometry.size(); ++i) {
    segmented.AddStep(robot.odometry[i]);
    const std::vector<Pose2> path(robot.path.begin() + segment_start, robot.path.begin() + i + 2);
    if (segmented.Due()) segmented.Learn(path);
    if ((i + 1) % segment == 0) {
      segmented.Settle(path);
      segment_start = i + 1;
    }
  }
  ASSERT_EQ(whole.updates().size(), segmented.updates().size());
  for (std::size_t k = 0; k < whole.updates().size(); ++k) {
    EXPECT_EQ(whole.updates()[k].pairs, segmented.updates()[k].pairs);
    EXPECT_DOUBLE_EQ(whole.updates()[k].model.mean_d_d, segmented.updates()[k].model.mean_d_d);
    EXPECT_DOUBLE_EQ(whole.updates()[k].model.sigma_t_t, segmented.updates()[k].model.sigma_t_t);
  }
}

// The filters learn on a synthetic log of a biased robot, bit-identically for any thread count.
SlamOptions SyntheticLearningOptions(std::size_t threads, FilterMode mode) {
  SlamOptions options = LearningOptions();
  options.motion.learn.every = 5;
  options.filter.particles = 5;
  options.filter.samples = 40;
  options.filter.seed = 5;
  options.filter.threads = threads;
  options.filter.mode = mode;
  options.hierarchy.segment_scans = 12;
  options.hierarchy.particles = 3;
  options.hierarchy.samples = 12;
  return options;
}

testing::SyntheticLog BiasedSyntheticLog() {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 20 : 40;
  log_options.odometry_distance_factor = 1.0 / 1.05;
  log_options.odometry_turn_factor = 1.0 / 0.97;
  log_options.odometry_noise = 0.01;
  return testing::MakeSyntheticLog(log_options);
}

TEST(MotionLearnerTest, FlatAndHierarchicalLearnDeterministically) {
  const testing::SyntheticLog log = BiasedSyntheticLog();
  for (FilterMode mode : {FilterMode::kFlat, FilterMode::kHierarchical}) {
    std::vector<std::vector<MotionModelUpdate>> updates;
    std::vector<std::vector<Pose2>> poses;
    for (std::size_t threads : {1u, 2u}) {
      const std::unique_ptr<SlamFilter> filter =
          MakeSlamFilter(SyntheticLearningOptions(threads, mode));
      for (const LaserScan& scan : log.scans) filter->ProcessScan(scan);
      filter->Finish();
      ASSERT_NE(filter->Motion(), nullptr);
      updates.push_back(filter->Motion()->updates());
      poses.push_back(filter->EstimatedPoses());
    }
    const char* name = FilterModeName(mode);
    ASSERT_FALSE(updates[0].empty()) << name;
    ASSERT_EQ(updates[0].size(), updates[1].size()) << name;
    for (std::size_t k = 0; k < updates[0].size(); ++k) {
      EXPECT_EQ(updates[0][k].step, updates[1][k].step) << name;
      EXPECT_EQ(updates[0][k].model.mean_d_d, updates[1][k].model.mean_d_d) << name;
      EXPECT_EQ(updates[0][k].model.sigma_t_t, updates[1][k].model.sigma_t_t) << name;
    }
    EXPECT_EQ(poses[0], poses[1]) << name;
  }
}

}  // namespace
}  // namespace dpslam
