// Hierarchical DP-SLAM (paper section 5) on the synthetic log: one pose per scan, a segment
// without drift noise reproduces the scan level's path, determinism over threads, bit-exact
// equivalence with the per-particle-copy reference at every level, no double counting of a
// segment's scans (by an order check and by an independent re-scoring), and a third level.

#include "dpslam/filter/hierarchical_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "testing/filter_equivalence.hpp"
#include "testing/reference_filter.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

using testing::CopyMapBackend;

SlamOptions SmallHierarchy(std::size_t levels = 2) {
  SlamOptions options = testing::EquivalenceOptions(5, 40, 3);
  options.filter.mode = FilterMode::kHierarchical;
  options.hierarchy.levels = levels;
  options.hierarchy.segment_scans = 8;
  options.hierarchy.segments_per_step = 2;
  options.hierarchy.particles = 4;
  options.hierarchy.samples = 30;
  return options;
}

std::vector<LaserScan> Scans(std::size_t count) {
  testing::SyntheticLogOptions log;
  log.scans = testing::kSanitizerBuild ? count / 2 : count;
  return testing::MakeSyntheticLog(log).scans;
}

template <class Filter>
void Feed(Filter& filter, const std::vector<LaserScan>& scans) {
  for (const LaserScan& scan : scans) filter.ProcessScan(scan);
  filter.Finish();
}

TEST(HierarchicalFilterTest, EveryScanGetsExactlyOnePose) {
  const auto scans = Scans(40);
  HierarchicalFilter filter(SmallHierarchy());
  for (const LaserScan& scan : scans) filter.ProcessScan(scan);
  EXPECT_THROW(filter.EstimatedPoses(), std::logic_error);  // the open segment is not placed
  filter.Finish();
  filter.Finish();  // idempotent
  const std::vector<Pose2> poses = filter.EstimatedPoses();
  ASSERT_EQ(poses.size(), scans.size());
  for (const Pose2& p : poses) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta));
  }
  // Every processed scan is in exactly one step of the top level.
  std::vector<int> seen(filter.Statistics(0).size(), 0);
  for (const Segment& unit : filter.TopUnits()) {
    for (std::size_t id : unit.scan_ids) ++seen.at(id);
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  // A segment per 8 processed scans (the last one open until Finish).
  const std::size_t processed = filter.Statistics(0).size();
  EXPECT_EQ(filter.Statistics(1).size(), (processed + 7) / 8);
  EXPECT_THROW(filter.ProcessScan(scans[0]), std::logic_error);
  // The filter tracks the robot: within a few cells of the truth at the end.
  testing::SyntheticLogOptions log;
  log.scans = scans.size();
  const auto truth = testing::MakeSyntheticLog(log).truth;
  EXPECT_LT(std::hypot(poses.back().x - truth.back().x, poses.back().y - truth.back().y), 0.15);
}

// The scan level draws the scan-matched proposals as the flat filter does (one helper each):
// on a false odometry jump the hierarchy's scan level draws them, and the ancestry map still
// matches the per-particle copies.
TEST(HierarchicalFilterTest, TheScanLevelDrawsScanMatchedProposalsOnAFalseJump) {
  testing::SyntheticLogOptions log;
  log.scans = testing::kSanitizerBuild ? 18 : 24;
  const auto made = testing::MakeSyntheticLog(log);
  const auto scans = testing::WithOdometryJump(made.scans, 15, Pose2{0.0, 0.2, 0.15});
  SlamOptions options = SmallHierarchy();
  options.motion = testing::TightMotionModel();
  ASSERT_GT(options.motion.scan_match_share, 0.0);
  HierarchicalFilter filter(options);
  BasicHierarchicalFilter<CopyMapBackend> reference(options);
  Feed(filter, scans);
  Feed(reference, scans);
  std::size_t matched = 0;
  for (const IterationStats& stats : filter.Statistics(0)) matched += stats.scan_matched;
  EXPECT_GE(matched, 1u);
  const std::vector<Pose2> poses = filter.EstimatedPoses();
  const std::vector<Pose2> reference_poses = reference.EstimatedPoses();
  ASSERT_EQ(poses.size(), reference_poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) EXPECT_EQ(poses[i], reference_poses[i]) << i;
}

TEST(HierarchicalFilterTest, WithoutDriftNoiseTheSegmentsReplayTheScanLevelPath) {
  SlamOptions options = SmallHierarchy();
  options.hierarchy.drift_sigma_xy_cells = 0.0;
  options.hierarchy.drift_sigma_theta_rad = 0.0;
  HierarchicalFilter filter(options);
  Feed(filter, Scans(40));
  const FilterEngine<AncestryMap>* top = filter.TopEngine();
  ASSERT_NE(top, nullptr);
  const std::vector<Pose2> path = top->BestPath();
  const std::vector<Segment>& units = filter.TopUnits();
  ASSERT_EQ(path.size(), units.size());
  ASSERT_GE(units.size(), 3u);  // 3 in sanitizer builds (half the scans), more otherwise
  // Each segment ends where the scan level's best path ended it: the high level adds nothing.
  for (std::size_t k = 0; k < units.size(); ++k) {
    EXPECT_NEAR(path[k].x, units[k].end_pose.x, 1e-9) << "segment " << k;
    EXPECT_NEAR(path[k].y, units[k].end_pose.y, 1e-9) << "segment " << k;
    EXPECT_NEAR(AngleDifference(path[k].theta, units[k].end_pose.theta), 0.0, 1e-9);
  }
}

TEST(HierarchicalFilterTest, ResultsDoNotDependOnTheThreadCount) {
  const auto scans = Scans(40);
  SlamOptions one = SmallHierarchy();
  one.filter.threads = 1;
  SlamOptions two = SmallHierarchy();
  two.filter.threads = 2;
  HierarchicalFilter a(one), b(two);
  Feed(a, scans);
  Feed(b, scans);
  testing::ExpectSamePoses(a.EstimatedPoses(), b.EstimatedPoses(), "trajectory", 0);
  EXPECT_EQ(a.BestMap().pixels, b.BestMap().pixels);
}

class HierarchyEquivalence : public ::testing::TestWithParam<std::size_t> {};

// The product (ancestry tree + cache) and the reference (map copies) agree bit for bit at every
// level: statistics of every step, the trajectory and the top level's map.
TEST_P(HierarchyEquivalence, AncestryMapMatchesMapCopiesAtEveryLevel) {
  const auto scans = Scans(48);
  const SlamOptions options = SmallHierarchy(GetParam());
  HierarchicalFilter library(options);
  BasicHierarchicalFilter<CopyMapBackend> reference(options);
  Feed(library, scans);
  Feed(reference, scans);
  ASSERT_EQ(library.LevelCount(), GetParam());
  for (std::size_t level = 0; level < library.LevelCount(); ++level) {
    const auto& a = library.Statistics(level);
    const auto& b = reference.Statistics(level);
    ASSERT_EQ(a.size(), b.size()) << "level " << level;
    ASSERT_GT(a.size(), 1u) << "level " << level;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].best_log_weight, b[i].best_log_weight) << "level " << level << " step " << i;
      ASSERT_EQ(a[i].after_full, b[i].after_full) << "level " << level << " step " << i;
      ASSERT_EQ(a[i].kept_distinct, b[i].kept_distinct) << "level " << level << " step " << i;
    }
  }
  testing::ExpectSamePoses(library.EstimatedPoses(), reference.EstimatedPoses(), "trajectory", 0);
  const OccupancyImage a = library.BestMap(), b = reference.BestMap();
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.pixels, b.pixels);
}

INSTANTIATE_TEST_SUITE_P(Levels, HierarchyEquivalence, ::testing::Values(2u, 3u),
                         [](const auto& level_info) {
                           return std::to_string(level_info.param) + "levels";
                         });

// A backend that records the order of map reads and writes within each step the test starts:
// it fails when a read follows a write of the same step, i.e. when a scan of a segment would
// be scored against a map that already holds one of the same segment's scans.
class OrderCheckingBackend : public CopyMapBackend {
 public:
  using CopyMapBackend::CopyMapBackend;
  void BeginTestStep() { written_in_step_ = false; }
  const CellStats* View(std::size_t particle, int cx, int cy) const {
    if (written_in_step_) ++reads_after_write_;
    ++reads_;
    return CopyMapBackend::View(particle, cx, cy);
  }
  void Observe(std::size_t particle, int cx, int cy, double chord_cells, bool hit) {
    written_in_step_ = true;
    CopyMapBackend::Observe(particle, cx, cy, chord_cells, hit);
  }
  mutable std::size_t reads_ = 0;
  mutable std::size_t reads_after_write_ = 0;

 private:
  bool written_in_step_ = false;
};

// The segments of the synthetic log as the scan level closes them (a hierarchical run's top
// units, which keep no beams, give the poses; the beams come from the log).
std::vector<StepObservation> SegmentsOfTheLog(const SlamOptions& options,
                                              const std::vector<LaserScan>& scans,
                                              std::vector<Pose2>& start_T_end) {
  HierarchicalFilter filter(options);
  Feed(filter, scans);
  std::vector<std::size_t> processed_scan;  // processed number -> scan index
  for (const IterationStats& s : filter.Statistics(0)) processed_scan.push_back(s.scan_index);
  std::vector<StepObservation> segments;
  for (const Segment& unit : filter.TopUnits()) {
    StepObservation observation;
    for (std::size_t i = 0; i < unit.scan_ids.size(); ++i) {
      const LaserScan& scan = scans[processed_scan[unit.scan_ids[i]]];
      observation.scans.push_back(ObservedScan{PrepareBeams(scan, options.laser),
                                               LaserMounting(scan, options.laser),
                                               unit.observation.scans[i].end_T_robot});
    }
    segments.push_back(std::move(observation));
    start_T_end.push_back(unit.start_T_end);
  }
  return segments;
}

TEST(HierarchyNoDoubleCounting, AllScansOfASegmentAreScoredBeforeAnyIsAdded) {
  const SlamOptions options = SmallHierarchy();
  std::vector<Pose2> motions;
  const auto segments = SegmentsOfTheLog(options, Scans(40), motions);
  ASSERT_GE(segments.size(), 3u);  // 3 in sanitizer builds (half the scans), more otherwise
  const ParallelExecutor serial(1);
  FilterEngine<OrderCheckingBackend> engine(HierarchyEngineOptions(options, 1),
                                            HierarchyBeamModel(options, 1), serial, 4, 4.0);
  IterationStats stats;
  engine.Start(Pose2{}, segments[0], stats);
  for (std::size_t k = 1; k < segments.size(); ++k) {
    engine.backend().BeginTestStep();
    std::vector<std::size_t> beams;
    for (const ObservedScan& s : segments[k].scans) beams.push_back(s.beams.size());
    const DriftSampler drift{motions[k], 0.8 / 35.0, 0.025};
    engine.Step(segments[k], CullingPlan::PerScan(beams), drift, drift, stats);
  }
  EXPECT_GT(engine.backend().reads_, 1000u);
  EXPECT_EQ(engine.backend().reads_after_write_, 0u);
}

// An independent oracle: every surviving proposal's weight is the sum, in scan and beam order,
// of the logs of its full beam likelihoods against its parent's map as it was before the step.
TEST(HierarchyNoDoubleCounting, WeightsEqualScoringAgainstTheMapBeforeTheStep) {
  const SlamOptions options = SmallHierarchy();
  std::vector<Pose2> motions;
  const auto segments = SegmentsOfTheLog(options, Scans(40), motions);
  const ParallelExecutor serial(1);
  const BeamModel model = HierarchyBeamModel(options, 1);
  FilterEngine<CopyMapBackend> engine(HierarchyEngineOptions(options, 1), model, serial, 4, 4.0);
  IterationStats stats;
  engine.Start(Pose2{}, segments[0], stats);
  std::size_t checked = 0;
  std::size_t no_evidence = 0;
  for (std::size_t k = 1; k < segments.size(); ++k) {
    std::vector<CopyMapBackend::CellMap> before;
    for (std::size_t p = 0; p < engine.Particles().size(); ++p) {
      before.push_back(engine.backend().MapOf(p));
    }
    std::vector<std::size_t> beams;
    for (const ObservedScan& s : segments[k].scans) beams.push_back(s.beams.size());
    const DriftSampler drift{motions[k], 0.8 / 35.0, 0.025};
    engine.Step(segments[k], CullingPlan::PerScan(beams), drift, drift, stats);
    const IterationDetail& detail = engine.LastDetail();
    const double cpm = model.cells_per_m;
    for (std::size_t i = 0; i < detail.proposal_poses.size(); ++i) {
      if (std::isinf(detail.log_weights[i])) continue;
      const auto& map = before[detail.proposal_parents[i]];
      const auto lookup = [&map](int cx, int cy) -> const CellStats* {
        const auto it = map.find(testing::CellKey(cx, cy));
        return it == map.end() ? nullptr : &it->second;
      };
      double sum = 0.0;
      for (const ObservedScan& scan : segments[k].scans) {
        const Pose2 laser =
            LaserPose(RobotPoseAtScan(detail.proposal_poses[i], scan), scan.robot_T_laser);
        // A beam with no evidence takes the mean of the scan's scored readings (CullProposals).
        double scan_sum = 0.0, reading_sum = 0.0;
        std::size_t readings = 0, missing = 0;
        for (const Beam& beam : scan.beams) {
          const double angle = laser.theta + beam.angle_rad;
          const double value = FullBeamLikelihood(lookup, model, laser.x * cpm, laser.y * cpm,
                                                  std::cos(angle), std::sin(angle), beam);
          if (value == kNoEvidence) {
            ++missing;
            continue;
          }
          scan_sum += std::log(value);
          if (!beam.no_return) {
            reading_sum += std::log(value);
            ++readings;
          }
        }
        no_evidence += missing;
        const double mean = readings == 0 ? 0.0 : reading_sum / static_cast<double>(readings);
        sum += scan_sum + mean * static_cast<double>(missing);
      }
      ASSERT_EQ(sum, detail.log_weights[i]) << "segment " << k << " proposal " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10u);
  EXPECT_GT(no_evidence, 100u);  // the segments do look at ground the map has not seen
}

}  // namespace
}  // namespace dpslam
