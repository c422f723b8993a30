// The small pieces around the filter engine on their own (they were only exercised through both
// filters at once, where a bug shows in neither): relative weights, the scan gate, the pose
// book, the occupancy image of a lineage, and the level in the random streams.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/filter/map_image.hpp"
#include "dpslam/random.hpp"

namespace dpslam {
namespace {

constexpr double kCulled = -std::numeric_limits<double>::infinity();

TEST(RelativeWeightsTest, TheBestIsOneAndCulledAreZero) {
  std::size_t best = 99;
  const std::vector<double> w = RelativeWeights({-5.0, kCulled, -3.0, -4.0}, best);
  EXPECT_EQ(best, 2u);
  EXPECT_EQ(w[2], 1.0);
  EXPECT_EQ(w[1], 0.0);
  EXPECT_DOUBLE_EQ(w[0], std::exp(-2.0));
  EXPECT_DOUBLE_EQ(w[3], std::exp(-1.0));
}

TEST(RelativeWeightsTest, LogWeightsFarBelowZeroDoNotUnderflowTheBest) {
  std::size_t best = 0;
  // exp(-2000) underflows to 0; relative to the best it is exp(0) and exp(-1).
  const std::vector<double> w = RelativeWeights({-2001.0, -2000.0, -3000.0}, best);
  EXPECT_EQ(best, 1u);
  EXPECT_EQ(w[1], 1.0);
  EXPECT_DOUBLE_EQ(w[0], std::exp(-1.0));
  EXPECT_EQ(w[2], 0.0);  // 1000 below the best: underflows to 0, which resampling accepts
}

TEST(RelativeWeightsTest, TheFirstOfTiedBestsIsTheBest) {
  std::size_t best = 99;
  RelativeWeights({kCulled, -1.0, -1.0}, best);
  EXPECT_EQ(best, 1u);
}

TEST(RelativeWeightsTest, AllCulledIsALogicError) {
  std::size_t best = 0;
  EXPECT_THROW(RelativeWeights({kCulled, kCulled}, best), std::logic_error);
}

LaserScan ScanAt(double x, double y, double theta, bool has_odometry = true) {
  LaserScan scan;
  scan.odom_T_robot = {x, y, theta};
  scan.has_odometry = has_odometry;
  return scan;
}

TEST(ScanGateTest, TheFirstScanThenDistanceOrTurn) {
  FilterOptions options;  // 0.05 m, 0.03 rad
  ScanGate gate(options);
  EXPECT_TRUE(gate.ShouldProcess(ScanAt(5.0, 5.0, 1.0)));  // the first scan, wherever it is
  gate.MarkProcessed(ScanAt(0.0, 0.0, 0.0));
  EXPECT_FALSE(gate.ShouldProcess(ScanAt(0.049, 0.0, 0.0)));
  EXPECT_TRUE(gate.ShouldProcess(ScanAt(0.05, 0.0, 0.0)));  // exactly 0.05 m
  EXPECT_TRUE(gate.ShouldProcess(ScanAt(-0.06, 0.0, 0.0)));  // backwards counts too
  EXPECT_FALSE(gate.ShouldProcess(ScanAt(0.0, 0.0, 0.0299)));
  EXPECT_TRUE(gate.ShouldProcess(ScanAt(0.0, 0.0, -0.0301)));  // a turn either way
  // The turn is measured across the wrap at +-pi.
  gate.MarkProcessed(ScanAt(0.0, 0.0, std::numbers::pi - 0.01));
  EXPECT_FALSE(gate.ShouldProcess(ScanAt(0.0, 0.0, -std::numbers::pi + 0.01)));
  EXPECT_TRUE(gate.ShouldProcess(ScanAt(0.0, 0.0, -std::numbers::pi + 0.03)));
}

TEST(ScanGateTest, AScanWithoutOdometryUsesTheLastOneSeen) {
  ScanGate gate{FilterOptions{}};
  gate.MarkProcessed(ScanAt(0.0, 0.0, 0.0));
  gate.MarkSeen(ScanAt(0.2, 0.0, 0.0));
  const LaserScan blind = ScanAt(99.0, 99.0, 0.0, /*has_odometry=*/false);
  EXPECT_EQ(gate.OdometryOf(blind).x, 0.2);
  EXPECT_TRUE(gate.ShouldProcess(blind));
}

TEST(ScanPoseBookTest, OnePosePerScanAndSkippedScansPlacedByOdometry) {
  ScanPoseBook book;
  book.Add(0, Pose2{});                  // scan 0: iteration 0
  book.Add(0, Pose2{0.01, 0.0, 0.0});    // scan 1 skipped: 1 cm of odometry after iteration 0
  book.Add(1, Pose2{});                  // scan 2: iteration 1
  book.Add(1, Pose2{0.0, 0.02, 0.1});    // scan 3 skipped
  const std::vector<Pose2> estimate = {{1.0, 2.0, 0.0}, {3.0, 4.0, std::numbers::pi / 2}};
  const std::vector<Pose2> poses = book.Resolve(estimate);
  ASSERT_EQ(poses.size(), book.size());
  ASSERT_EQ(poses.size(), 4u);
  EXPECT_DOUBLE_EQ(poses[0].x, 1.0);
  EXPECT_DOUBLE_EQ(poses[1].x, 1.01);
  EXPECT_DOUBLE_EQ(poses[2].y, 4.0);
  // The odometry since iteration 1 is applied in its frame (heading pi/2): +y becomes -x.
  EXPECT_NEAR(poses[3].x, 3.0 - 0.02, 1e-12);
  EXPECT_NEAR(poses[3].y, 4.0, 1e-12);
  EXPECT_NEAR(poses[3].theta, std::numbers::pi / 2 + 0.1, 1e-12);
  // Fewer iteration poses than the book needs is an error, not a silent guess.
  EXPECT_THROW(book.Resolve({{0.0, 0.0, 0.0}}), std::out_of_range);
}

TEST(OccupancyFromCellsTest, HitsAreDarkFreeIsWhiteUnseenIsUnknown) {
  // Three observed cells in a row at y = 0: a wall (many hits), free space, one hit in a long
  // trace; the prior distance (4 cells) is left out of the image.
  struct Cell {
    int cx, cy;
    CellStats stats;
  };
  const std::vector<Cell> cells = {
      {10, 0, {4.0 + 1.0, 3.0}}, {11, 0, {4.0 + 20.0, 0.0}}, {12, 0, {4.0 + 20.0, 1.0}}};
  const OccupancyImage image = OccupancyFromCells(
      [&](auto&& f) {
        for (const Cell& c : cells) f(c.cx, c.cy, c.stats);
      },
      /*cells_per_m=*/20.0, /*prior_distance_cells=*/4.0);
  // Two cells of margin around the cells seen.
  EXPECT_EQ(image.width, 3 + 4);
  EXPECT_EQ(image.height, 1 + 4);
  EXPECT_DOUBLE_EQ(image.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(image.origin_x_m, 8 * 0.05);
  EXPECT_DOUBLE_EQ(image.origin_y_m, -2 * 0.05);
  const int row = 2;  // y = 0 is the middle row (row 0 is the top)
  EXPECT_EQ(image.at(2, row), std::lround(254.0 * std::exp(-3.0)));  // 1 - p, p = 1 - e^-3
  EXPECT_EQ(image.at(3, row), OccupancyImage::kFree);
  EXPECT_EQ(image.at(4, row), std::lround(254.0 * std::exp(-1.0 / 20.0)));
  EXPECT_EQ(image.at(0, 0), OccupancyImage::kUnknown);
  EXPECT_EQ(image.at(3, row - 1), OccupancyImage::kUnknown);
  // An empty map is an empty image.
  EXPECT_EQ(OccupancyFromCells([](auto&&) {}, 20.0, 4.0).width, 0);
}

TEST(OccupancyFromCellsTest, AnObservedCellNeverTakesTheUnknownValue) {
  // 254 (1 - p) = 205 for p = 49/254: such a cell is written 204.
  const double p = 49.0 / 254.0;
  const double rate = -std::log(1.0 - p);
  const CellStats stats{4.0 + 1.0 / rate, 1.0};
  const OccupancyImage image =
      OccupancyFromCells([&](auto&& f) { f(0, 0, stats); }, 20.0, 4.0);
  EXPECT_EQ(image.at(2, 2), OccupancyImage::kUnknown - 1);
}

TEST(RandomStreamTest, LevelsIterationsPurposesAndIndicesGiveDistinctStreams) {
  const auto first = [](std::uint32_t level, std::uint64_t iteration, StreamPurpose purpose,
                        std::uint64_t index) {
    return Random::Stream(7, level, iteration, purpose, index).NextU64();
  };
  const std::uint64_t base = first(0, 3, StreamPurpose::kMotion, 5);
  EXPECT_EQ(base, first(0, 3, StreamPurpose::kMotion, 5));
  EXPECT_NE(base, first(1, 3, StreamPurpose::kMotion, 5));  // the same draw one level up
  EXPECT_NE(base, first(0, 4, StreamPurpose::kMotion, 5));
  EXPECT_NE(base, first(0, 3, StreamPurpose::kRecovery, 5));
  EXPECT_NE(base, first(0, 3, StreamPurpose::kMotion, 6));
  EXPECT_NE(Random::Stream(8, 0, 3, StreamPurpose::kMotion, 5).NextU64(), base);
}

}  // namespace
}  // namespace dpslam
