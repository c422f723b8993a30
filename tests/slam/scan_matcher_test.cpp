// The scan-matched proposals (issue 11 item 5): the scan-to-scan match on synthetic scans of a
// known motion, the proposal sampler's mixture, and the flat filter following the scans through
// a false odometry jump with them (and not without them).

#include "dpslam/filter/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/motion_model.hpp"
#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

constexpr double kCellsPerM = 35.0;
constexpr double kMaxRange_m = 7.95;

// 181 beams over 180 degrees from a laser at `robot` (laser at the pivot), ranges from `cast`.
template <class Cast>
std::vector<Beam> ScanFrom(const Pose2& robot, const Cast& cast) {
  std::vector<Beam> beams;
  for (int i = 0; i < 181; ++i) {
    Beam beam;
    beam.angle_rad = (i - 90) * std::numbers::pi / 180.0;
    const double r = cast(robot, robot.theta + beam.angle_rad);
    beam.no_return = !(r < kMaxRange_m);
    beam.range_cells = (beam.no_return ? kMaxRange_m : r) * kCellsPerM;
    beams.push_back(beam);
  }
  return beams;
}

LaserModelOptions Laser() {
  LaserModelOptions laser;
  laser.cells_per_m = kCellsPerM;
  laser.max_range_m = kMaxRange_m;
  return laser;
}

std::vector<Point2> RoomPoints(const Pose2& robot) {
  return ReturnPoints(ScanFrom(robot, testing::CastSyntheticRay), Pose2{}, kCellsPerM);
}

// A straight corridor along x between walls at y = -1 and y = 1, with no end in range.
double CastCorridor(const Pose2& origin, double angle_rad) {
  const double s = std::sin(angle_rad);
  if (std::fabs(s) < 1e-9) return std::numeric_limits<double>::infinity();
  return s > 0.0 ? (1.0 - origin.y) / s : (-1.0 - origin.y) / s;
}

TEST(ScanMatcherTest, ReturnPointsLeaveOutNoReturnsAndApplyTheMounting) {
  std::vector<Beam> beams(3);
  beams[0] = {0.0, 2.0 * kCellsPerM, false};
  beams[1] = {std::numbers::pi / 2.0, kMaxRange_m * kCellsPerM, true};
  beams[2] = {std::numbers::pi / 2.0, 1.0 * kCellsPerM, false};
  const auto points = ReturnPoints(beams, Pose2{0.4, 0.1, 0.0}, kCellsPerM);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NEAR(points[0].x, 2.4, 1e-12);
  EXPECT_NEAR(points[0].y, 0.1, 1e-12);
  EXPECT_NEAR(points[1].x, 0.4, 1e-12);
  EXPECT_NEAR(points[1].y, 1.1, 1e-12);
}

TEST(ScanMatcherTest, LikelihoodFieldIsZeroAtAReturnAndFlooredFarFromIt) {
  const LikelihoodField field(std::vector<Point2>{{1.0, 2.0}});
  EXPECT_GT(field.LogLikelihood(1.0, 2.0), -0.1);
  const double sigma = LikelihoodField::kSigma_m;
  EXPECT_NEAR(field.LogLikelihood(1.0 + sigma, 2.0), -0.5, 0.25);
  EXPECT_EQ(field.LogLikelihood(1.0 + 4.0 * sigma, 2.0), LikelihoodField::kFloor);
  EXPECT_EQ(field.LogLikelihood(50.0, -50.0), LikelihoodField::kFloor);
}

// The wedged robot: the odometry says 0.12 m ahead, the scans say it hardly moved.
TEST(ScanMatcherTest, FindsTheScansMotionWhenTheOdometryRanOn) {
  const Pose2 start{3.0, 3.0, 0.4};
  const Pose2 motion{0.015, -0.01, 0.02};
  const LikelihoodField reference(RoomPoints(start));
  const auto match =
      MatchScans(reference, RoomPoints(start * motion), Pose2{0.12, 0.0, 0.0}, kMaxRange_m);
  ASSERT_TRUE(match.has_value());
  EXPECT_NEAR(match->reference_T_current.x, motion.x, 0.01);
  EXPECT_NEAR(match->reference_T_current.y, motion.y, 0.01);
  EXPECT_NEAR(match->reference_T_current.theta, motion.theta, 0.004);
  EXPECT_GT(match->mean_log_likelihood, -0.5);
}

// A large step between scans (a log that keeps one scan every 0.7 m), the odometry 10 % short.
TEST(ScanMatcherTest, FindsALargeStepInsideItsWiderWindow) {
  const Pose2 start{2.0, 2.5, 0.2};
  const Pose2 motion{0.7, 0.05, 0.3};
  const LikelihoodField reference(RoomPoints(start));
  const auto match =
      MatchScans(reference, RoomPoints(start * motion), Pose2{0.63, 0.0, 0.27}, kMaxRange_m);
  ASSERT_TRUE(match.has_value());
  EXPECT_NEAR(match->reference_T_current.x, motion.x, 0.015);
  EXPECT_NEAR(match->reference_T_current.y, motion.y, 0.015);
  EXPECT_NEAR(match->reference_T_current.theta, motion.theta, 0.006);
}

// Along a corridor whose ends the laser cannot see, the scans fix y and theta but not x: the
// match keeps the odometry's travel there.
TEST(ScanMatcherTest, KeepsTheOdometrysTravelAlongAFeaturelessCorridor) {
  const Pose2 start{0.0, 0.1, 0.0};
  const Pose2 motion{0.1, 0.03, 0.02};
  const auto corridor = [](const Pose2& robot) {
    return ReturnPoints(ScanFrom(robot, CastCorridor), Pose2{}, kCellsPerM);
  };
  const LikelihoodField reference(corridor(start));
  const Pose2 guess{0.25, 0.0, 0.0};
  const auto match = MatchScans(reference, corridor(start * motion), guess, kMaxRange_m);
  ASSERT_TRUE(match.has_value());
  EXPECT_NEAR(match->reference_T_current.x, guess.x, 0.03);
  EXPECT_NEAR(match->reference_T_current.theta, motion.theta, 0.006);
  // y in the reference frame: the corridor's walls fix the lateral offset.
  EXPECT_NEAR(start.y + match->reference_T_current.y, (start * motion).y, 0.015);
}

// A person walking toward the robot down that corridor: the only thing along it that changes
// between the scans. Matched on the person alone the robot would run to meet them; the match
// must not move the robot away from the odometry on the word of those few returns.
TEST(ScanMatcherTest, DoesNotFollowAPersonWalkingDownAFeaturelessCorridor) {
  const auto scene = [](const Pose2& robot, const Point2& person) {
    const auto cast = [&](const Pose2& origin, double angle_rad) {
      double r = CastCorridor(origin, angle_rad);
      // The person: a circle of radius 0.2 m.
      const double dx = person.x - origin.x, dy = person.y - origin.y;
      const double along = dx * std::cos(angle_rad) + dy * std::sin(angle_rad);
      const double miss2 = dx * dx + dy * dy - along * along;
      if (along > 0.0 && miss2 < 0.04) r = std::min(r, along - std::sqrt(0.04 - miss2));
      return r;
    };
    return ReturnPoints(ScanFrom(robot, cast), Pose2{}, kCellsPerM);
  };
  const Pose2 start{0.0, 0.0, 0.0};
  const Pose2 motion{0.1, 0.0, 0.0};  // the odometry is right
  const LikelihoodField reference(scene(start, {3.0, 0.0}));
  // The person came 0.2 m closer than the robot's own motion explains.
  const auto match = MatchScans(reference, scene(start * motion, {2.8, 0.0}), motion, kMaxRange_m);
  if (match) {
    EXPECT_NEAR(match->reference_T_current.x, motion.x, 0.03);
    EXPECT_NEAR(match->reference_T_current.y, motion.y, 0.01);
  }
}

TEST(ScanMatcherTest, RefusesScansWithTooFewReturns) {
  std::vector<Point2> few;
  for (std::size_t i = 0; i + 1 < kMinScanMatchReturns; ++i) {
    few.push_back({1.0, 0.1 * static_cast<double>(i)});
  }
  const LikelihoodField reference(few);
  EXPECT_FALSE(MatchScans(reference, few, Pose2{}, kMaxRange_m).has_value());
  // A scan that matches nothing (the reference far away) is refused too.
  const LikelihoodField room(RoomPoints(Pose2{3.0, 3.0, 0.0}));
  std::vector<Point2> elsewhere;
  for (int i = 0; i < 50; ++i) elsewhere.push_back({40.0 + 0.1 * i, 40.0});
  EXPECT_FALSE(MatchScans(room, elsewhere, Pose2{}, kMaxRange_m).has_value());
}

TEST(ScanMatchTrackerTest, MatchesEachScanAgainstTheLastOne) {
  ScanMatchTracker tracker;
  const Pose2 a{3.0, 3.0, 0.0};
  const Pose2 b = a * Pose2{0.1, 0.0, 0.05};
  const Pose2 c = b * Pose2{0.1, 0.0, -0.05};
  const auto beams_of = [](const Pose2& p) { return ScanFrom(p, testing::CastSyntheticRay); };
  EXPECT_FALSE(tracker.Track(beams_of(a), Pose2{}, Laser(), Pose2{}).has_value());
  const auto ab = tracker.Track(beams_of(b), Pose2{}, Laser(), Pose2{0.1, 0.0, 0.0});
  ASSERT_TRUE(ab.has_value());
  // Which reference each scan is matched against (the accuracy is the tests' above): c against
  // b turns back by 0.05 rad, c against a would not turn at all.
  EXPECT_NEAR(ab->theta, 0.05, 0.01);
  const auto bc = tracker.Track(beams_of(c), Pose2{}, Laser(), Pose2{0.1, 0.0, 0.0});
  ASSERT_TRUE(bc.has_value());
  EXPECT_NEAR(bc->theta, -0.05, 0.01);
}

TEST(ScanMatchedProposalsTest, TheComponentExistsOnlyWithAShareAMatchAndADisagreement) {
  MotionModelOptions options;
  options.scan_match_share = 0.0;
  // The odometry says 0.1 m ahead (3.5 cells): D deviation max(0.156 x 3.5, 0.2) = 0.546 cells.
  const MotionDistribution model = ComputeMotionDistribution(options, OdometryIncrement{3.5, 0.0});
  ASSERT_NEAR(model.sigma.d_cells, 0.546, 1e-9);
  const Pose2 stood_still{0.0, 0.0, 0.0};  // the scans: the robot did not move (3.5 cells off)
  EXPECT_FALSE(ScanMatchedComponent(options, model, stood_still, kCellsPerM).has_value());
  options.scan_match_share = 0.3;
  EXPECT_FALSE(ScanMatchedComponent(options, model, std::nullopt, kCellsPerM).has_value());
  const auto component = ScanMatchedComponent(options, model, stood_still, kCellsPerM);
  ASSERT_TRUE(component.has_value());
  EXPECT_EQ(component->share, 0.3);
  EXPECT_NEAR(component->mean.d_cells, 0.0, 1e-12);
  EXPECT_EQ(component->sigma.c_cells, options.scan_match_sigma_cells);
  EXPECT_EQ(component->sigma.t_rad, options.scan_match_sigma_rad);
  // The gate: the difference's D deviation is hypot(0.546, 0.5) = 0.740 cells, 3 of them 2.221
  // cells (6.35 cm). A match 6.2 cm short of the odometry agrees with it, 6.5 cm short does not.
  EXPECT_FALSE(
      ScanMatchedComponent(options, model, Pose2{0.038, 0.0, 0.0}, kCellsPerM).has_value());
  EXPECT_TRUE(ScanMatchedComponent(options, model, Pose2{0.035, 0.0, 0.0}, kCellsPerM).has_value());
  // ... and so in the turn: hypot(0.025, 0.01) rad, 3 of them 0.0808 rad.
  EXPECT_FALSE(
      ScanMatchedComponent(options, model, Pose2{0.1, 0.0, 0.078}, kCellsPerM).has_value());
  EXPECT_TRUE(ScanMatchedComponent(options, model, Pose2{0.1, 0.0, 0.084}, kCellsPerM).has_value());
}

TEST(ScanMatchedProposalsTest, TheSamplerDrawsTheComponentAtItsShare) {
  const MotionDistribution odometry =
      ComputeMotionDistribution(MotionModelOptions{}, OdometryIncrement{7.0, 0.0});
  const Pose2 parent{1.0, 2.0, 0.5};
  // Without a component the sampler is the motion model's, draw for draw.
  const MotionSampler plain{odometry, kCellsPerM, std::nullopt};
  for (std::uint64_t k = 0; k < 20; ++k) {
    Random a = Random::Stream(3, 0, 1, StreamPurpose::kMotion, k);
    Random b = Random::Stream(3, 0, 1, StreamPurpose::kMotion, k);
    const Proposal proposal = plain(parent, a);
    EXPECT_EQ(proposal.pose, ApplyMotion(parent, SampleMotion(odometry, b), kCellsPerM));
    EXPECT_EQ(proposal.log_importance, 0.0);
  }
  // The component 0.2 m sideways of the odometry with no spread: a share of the draws land
  // exactly on it, the others near the odometry's 0.2 m ahead.
  const ScanMatchedMotion scan{0.25, MotionBetween(Pose2{}, Pose2{0.0, 0.2, 0.0}, kCellsPerM),
                               MotionSample{}};
  const MotionSampler mixed{odometry, kCellsPerM, scan};
  const Pose2 on_scan = parent * Pose2{0.0, 0.2, 0.0};
  int from_scan = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    Random rng = Random::Stream(3, 0, 1, StreamPurpose::kMotion, k);
    const Proposal proposal = mixed(parent, rng);
    const Pose2& p = proposal.pose;
    if (std::hypot(p.x - on_scan.x, p.y - on_scan.y) < 1e-9) {
      ++from_scan;
      // 0.2 m sideways is 35 deviations of C for the model: the factor model / mixture is tiny.
      EXPECT_LT(proposal.log_importance, -100.0);
    } else {
      // Where the component has no mass the mixture is 0.75 x the model.
      EXPECT_NEAR(proposal.log_importance, -std::log(0.75), 1e-9);
    }
  }
  EXPECT_NEAR(static_cast<double>(from_scan) / n, 0.25, 0.03);
}

// The importance factor is model / mixture: with a component that has a spread, a draw where
// both have density gets log(p / ((1 - w) p + w g)) exactly.
TEST(ScanMatchedProposalsTest, TheImportanceFactorIsTheModelOverTheMixture) {
  const MotionDistribution odometry =
      ComputeMotionDistribution(MotionModelOptions{}, OdometryIncrement{3.5, 0.0});
  const ScanMatchedMotion scan{0.2, MotionSample{0.1, 3.0, 0.01}, MotionSample{0.5, 0.5, 0.01}};
  const MotionSampler sampler{odometry, kCellsPerM, scan};
  const Pose2 parent{0.0, 0.0, 0.0};
  for (std::uint64_t k = 0; k < 50; ++k) {
    Random rng = Random::Stream(5, 0, 2, StreamPurpose::kMotion, k);
    const Proposal proposal = sampler(parent, rng);
    const MotionSample motion = MotionBetween(parent, proposal.pose, kCellsPerM);
    const double p = std::exp(MotionLogDensity(odometry, motion));
    const double g = std::exp(MotionLogDensity(scan, motion));
    EXPECT_NEAR(proposal.log_importance, std::log(p / (0.8 * p + 0.2 * g)), 1e-6) << k;
  }
}

TEST(SlamOptionsTest, ScanMatchOptionsAreValidated) {
  MotionModelOptions options;
  options.scan_match_share = 1.5;
  try {
    options.Validate();
    ADD_FAILURE() << "share 1.5 accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "motion.scan_match_share");
  }
  options.scan_match_share = 0.2;
  options.scan_match_sigma_rad = -0.1;
  try {
    options.Validate();
    ADD_FAILURE() << "negative sigma accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "motion.scan_match_sigma_rad");
  }
}

// How much the flat filter's position error (filter seed `seed`) grows over a false odometry
// jump of 0.3 m sideways and 0.15 rad at scan 15 of the synthetic log: error at scan 16 less
// the error at scan 14, recovery off.
double ErrorGrowthOverAFalseJump(double scan_match_share, std::uint64_t seed,
                                 std::size_t* matched) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = 17;
  const auto log = testing::MakeSyntheticLog(log_options);
  const std::vector<LaserScan> scans =
      testing::WithOdometryJump(log.scans, 15, Pose2{0.0, 0.3, 0.15});
  SlamOptions options = testing::EquivalenceOptions(10, 100, seed);
  options.motion = testing::TightMotionModel();
  options.motion.scan_match_share = scan_match_share;
  FlatFilter filter(options);
  std::vector<double> errors;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    if (const auto stats = filter.ProcessScan(scans[i]); stats && stats->scan_matched) ++*matched;
    const Pose2 estimate = filter.EstimatedPoses().back();
    errors.push_back(std::hypot(estimate.x - log.truth[i].x, estimate.y - log.truth[i].y));
  }
  return errors[16] - errors[14];
}

// Over four filter seeds (at seeds 1-4 the growth without the proposals ranges over
// 0.09-0.22 m, with them over -0.009-0.025 m): the means, and each seed grows less with them
// than without.
TEST(ScanMatchedProposalsTest, TheFilterFollowsTheScansThroughAFalseOdometryJump) {
  constexpr int kSeeds = 4;
  double without_sum = 0.0, with_sum = 0.0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::size_t matched_off = 0, matched_on = 0;
    const double without = ErrorGrowthOverAFalseJump(0.0, seed, &matched_off);
    const double with = ErrorGrowthOverAFalseJump(0.2, seed, &matched_on);
    EXPECT_EQ(matched_off, 0u) << "seed " << seed;
    EXPECT_GE(matched_on, 1u) << "seed " << seed;  // at least the jump's step
    EXPECT_LT(with, without) << "seed " << seed;
    without_sum += without;
    with_sum += with;
  }
  EXPECT_LT(with_sum / kSeeds, 0.03)
      << "with scan-matched proposals the estimate follows the scans";
  EXPECT_GT(without_sum / kSeeds, 0.08) << "without them the jump goes into the estimate";
}

}  // namespace
}  // namespace dpslam
