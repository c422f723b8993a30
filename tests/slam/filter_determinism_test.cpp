// Determinism: results are bit-identical for any thread count and for repeated runs.

#include <gtest/gtest.h>

#include <vector>

#include "dpslam/filter/flat_filter.hpp"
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
