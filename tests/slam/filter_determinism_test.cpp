// Determinism: results are bit-identical for any thread count and for repeated runs.

#include <gtest/gtest.h>

#include <vector>

#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/hierarchical_filter.hpp"
#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

struct FilterRun {
  std::vector<std::vector<double>> log_weights;
  std::vector<std::vector<std::size_t>> kept;
  std::vector<Pose2> trajectory;
  std::size_t entries = 0;
};

FilterRun RunFilter(const std::vector<LaserScan>& scans, std::size_t threads) {
  SlamOptions options;
  options.filter.particles = 10;
  options.filter.samples = 100;
  options.filter.seed = 11;
  options.filter.threads = threads;
  FlatFilter filter(options);
  FilterRun run;
  for (const LaserScan& scan : scans) {
    if (filter.ProcessScan(scan)) {
      run.log_weights.push_back(filter.LastDetail().log_weights);
      run.kept.push_back(filter.LastDetail().kept);
    }
  }
  run.trajectory = filter.EstimatedPoses();
  run.entries = filter.Map().EntryCount();
  return run;
}

TEST(FilterDeterminismTest, OneAndTwoThreadsGiveBitIdenticalResults) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 8 : 30;
  const auto log = testing::MakeSyntheticLog(log_options);
  const FilterRun one = RunFilter(log.scans, 1);
  const FilterRun two = RunFilter(log.scans, 2);
  const FilterRun again = RunFilter(log.scans, 2);
  ASSERT_EQ(one.log_weights.size(), two.log_weights.size());
  for (std::size_t i = 0; i < one.log_weights.size(); ++i) {
    ASSERT_EQ(one.log_weights[i], two.log_weights[i]) << "iteration " << i;
    ASSERT_EQ(one.kept[i], two.kept[i]) << "iteration " << i;
    ASSERT_EQ(two.log_weights[i], again.log_weights[i]) << "iteration " << i;
  }
  ASSERT_EQ(one.trajectory.size(), log.scans.size());
  for (std::size_t i = 0; i < one.trajectory.size(); ++i) {
    ASSERT_EQ(one.trajectory[i], two.trajectory[i]) << "scan " << i;
  }
  EXPECT_EQ(one.entries, two.entries);
}

// The flat filter's poses over `scans` relabelled as `kind`, and the sigma it used.
struct SigmaRun {
  std::vector<Pose2> poses;
  double sigma_m = 0.0;
};
SigmaRun RunAs(std::vector<LaserScan> scans, LaserMessageKind kind, const SlamOptions& options) {
  for (LaserScan& scan : scans) scan.kind = kind;
  FlatFilter filter(options);
  for (const LaserScan& scan : scans) filter.ProcessScan(scan);
  return {filter.EstimatedPoses(), filter.options().laser.sigma_m};
}

// LaserModelOptions::sigma_source: by default the first scan's log format chooses the sigma
// (ResolveLaserSigma), and the engine scores with it: the run equals one given that sigma.
TEST(FilterDeterminismTest, TheLaserSigmaComesFromTheFirstScansLogFormat) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 8 : 20;
  const auto log = testing::MakeSyntheticLog(log_options);
  SlamOptions defaults;
  defaults.filter.particles = 10;
  defaults.filter.samples = 100;
  auto given = [&](double sigma_m) {
    SlamOptions options = defaults;
    options.laser.sigma_m = sigma_m;
    options.laser.sigma_source = LaserSigmaSource::kGiven;
    return options;
  };
  const double other_log_sigma = kOtherLogSigmaNoise_m + 1.0 / defaults.laser.cells_per_m;
  const SigmaRun carmen = RunAs(log.scans, LaserMessageKind::kFlaser, defaults);
  EXPECT_DOUBLE_EQ(carmen.sigma_m, other_log_sigma);
  EXPECT_EQ(carmen.poses, RunAs(log.scans, LaserMessageKind::kFlaser, given(other_log_sigma)).poses);
  EXPECT_NE(carmen.poses, RunAs(log.scans, LaserMessageKind::kFlaser, given(0.13)).poses);
  const SigmaRun native = RunAs(log.scans, LaserMessageKind::kNative, defaults);
  EXPECT_DOUBLE_EQ(native.sigma_m, 0.13);
  EXPECT_EQ(native.poses, RunAs(log.scans, LaserMessageKind::kNative, given(0.13)).poses);
  EXPECT_DOUBLE_EQ(RunAs(log.scans, LaserMessageKind::kFlaser, given(0.2)).sigma_m, 0.2);

  SlamOptions hierarchical = defaults;
  hierarchical.filter.mode = FilterMode::kHierarchical;
  HierarchicalFilter filter(hierarchical);
  LaserScan first = log.scans[0];
  first.kind = LaserMessageKind::kRobotLaser1;
  filter.ProcessScan(first);
  EXPECT_DOUBLE_EQ(filter.options().laser.sigma_m, other_log_sigma);
}

TEST(FilterDeterminismTest, SyntheticRunTracksTheTruePath) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 15 : 60;
  const auto log = testing::MakeSyntheticLog(log_options);
  SlamOptions options;
  options.filter.particles = 10;
  options.filter.samples = 100;
  FlatFilter filter(options);
  for (const LaserScan& scan : log.scans) filter.ProcessScan(scan);
  const auto poses = filter.EstimatedPoses();
  ASSERT_EQ(poses.size(), log.truth.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    worst = std::max(worst, std::hypot(poses[i].x - log.truth[i].x, poses[i].y - log.truth[i].y));
  }
  EXPECT_LT(worst, 0.25) << "the filter lost track of the synthetic robot";
  const OccupancyImage map = filter.BestMap();
  // The east wall (x = 10 m) ahead of the start is mapped occupied, the corridor before it free.
  auto pixel = [&](double x, double y) {
    const int col = static_cast<int>((x - map.origin_x_m) / map.resolution_m);
    const int row = map.height - 1 - static_cast<int>((y - map.origin_y_m) / map.resolution_m);
    return map.at(col, row);
  };
  int wall_hits = 0;
  // A wall cell hit a few times is darker than unknown (1 hit over the 4-cell prior: p = 0.2).
  for (double x = 9.97; x <= 10.03; x += 1.0 / 35.0) {
    wall_hits += pixel(x, 1.5) < OccupancyImage::kUnknown ? 1 : 0;
  }
  EXPECT_GE(wall_hits, 1) << "the east wall is not in the map";
  EXPECT_EQ(pixel(5.0, 1.5), OccupancyImage::kFree);
  EXPECT_EQ(pixel(8.0, 1.0), OccupancyImage::kFree);
}

}  // namespace
}  // namespace dpslam
