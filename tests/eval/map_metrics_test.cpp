#include "dpeval/map_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "dpeval/distance_transform.hpp"

namespace dpeval {
namespace {

TEST(DistanceTransformTest, MatchesBruteForceOnRandomMasks) {
  std::mt19937 prng(42);
  for (int trial = 0; trial < 30; ++trial) {
    const int width = 1 + static_cast<int>(prng() % 40);
    const int height = 1 + static_cast<int>(prng() % 40);
    const auto density = 1 + prng() % 50;  // percent
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) * height);
    for (auto& m : mask) m = (prng() % 100) < density ? 1 : 0;
    const std::vector<double> d2 = SquaredDistanceTransform(mask, width, height);
    for (int r = 0; r < height; ++r) {
      for (int c = 0; c < width; ++c) {
        double best = std::numeric_limits<double>::infinity();
        for (int rr = 0; rr < height; ++rr) {
          for (int cc = 0; cc < width; ++cc) {
            if (mask[static_cast<std::size_t>(rr) * width + cc] == 0) continue;
            best = std::min(best, static_cast<double>((rr - r) * (rr - r) + (cc - c) * (cc - c)));
          }
        }
        ASSERT_EQ(d2[static_cast<std::size_t>(r) * width + c], best)
            << "trial " << trial << " cell " << c << "," << r;
      }
    }
  }
}

TEST(DistanceTransformTest, EmptyMaskIsInfiniteAndBadSizeThrows) {
  const std::vector<double> d2 = SquaredDistanceTransform(std::vector<std::uint8_t>(6, 0), 3, 2);
  for (double d : d2) EXPECT_TRUE(std::isinf(d));
  EXPECT_THROW(SquaredDistanceTransform(std::vector<std::uint8_t>(5, 0), 3, 2),
               std::invalid_argument);
}

// A free image (everything observed) of width x height with origin (ox, oy).
OccupancyImage FreeImage(int width, int height, double resolution_m, double ox = 0.0,
                         double oy = 0.0) {
  OccupancyImage image;
  image.width = width;
  image.height = height;
  image.resolution_m = resolution_m;
  image.origin_x_m = ox;
  image.origin_y_m = oy;
  image.pixels.assign(static_cast<std::size_t>(width) * height, OccupancyImage::kFree);
  return image;
}

void Set(OccupancyImage& image, int col, int row, std::uint8_t value) {
  image.pixels[static_cast<std::size_t>(row) * image.width + col] = value;
}

// A 100 x 80 room of 5 cm cells with walls on its border and a pillar inside.
OccupancyImage Room() {
  OccupancyImage room = FreeImage(100, 80, 0.05, -2.0, -1.0);
  for (int c = 0; c < room.width; ++c) {
    Set(room, c, 0, OccupancyImage::kOccupied);
    Set(room, c, room.height - 1, OccupancyImage::kOccupied);
  }
  for (int r = 0; r < room.height; ++r) {
    Set(room, 0, r, OccupancyImage::kOccupied);
    Set(room, room.width - 1, r, OccupancyImage::kOccupied);
  }
  for (int c = 40; c < 45; ++c) {
    for (int r = 30; r < 35; ++r) Set(room, c, r, OccupancyImage::kOccupied);
  }
  return room;
}

TEST(CellGeometryTest, CentreAndLookupAgree) {
  OccupancyImage image = FreeImage(10, 6, 0.5, 1.0, 2.0);
  const Point2 bottom_left = CellCenter(image, 0, 5);
  EXPECT_DOUBLE_EQ(bottom_left.x, 1.25);
  EXPECT_DOUBLE_EQ(bottom_left.y, 2.25);
  const Point2 top_right = CellCenter(image, 9, 0);
  EXPECT_DOUBLE_EQ(top_right.x, 5.75);
  EXPECT_DOUBLE_EQ(top_right.y, 4.75);
  image.origin_yaw_rad = 0.7;
  for (int r = 0; r < image.height; ++r) {
    for (int c = 0; c < image.width; ++c) {
      const CellIndex found = CellAt(image, CellCenter(image, c, r));
      EXPECT_EQ(found.col, c);
      EXPECT_EQ(found.row, r);
    }
  }
  EXPECT_FALSE(Contains(image, CellAt(image, {0.0, 0.0})));
}

TEST(CellClassTest, ThresholdsAndUnknown) {
  OccupancyImage image = FreeImage(4, 1, 0.05);
  Set(image, 0, 0, 0);
  Set(image, 1, 0, 89);   // p = 0.651 >= 0.65: occupied
  Set(image, 2, 0, 90);   // p = 0.647: not occupied, but known
  Set(image, 3, 0, OccupancyImage::kUnknown);
  EXPECT_TRUE(IsOccupied(image, 0, 0));
  EXPECT_TRUE(IsOccupied(image, 1, 0));
  EXPECT_FALSE(IsOccupied(image, 2, 0));
  EXPECT_TRUE(IsKnown(image, 2, 0));
  EXPECT_FALSE(IsKnown(image, 3, 0));
}

TEST(MapMetricsTest, MapEqualToTheTruthScoresPerfectly) {
  const OccupancyImage room = Room();
  const MapMetrics m = ComputeMapMetrics(room, room, Pose2{});
  EXPECT_EQ(m.estimate_occupied_cells, m.truth_occupied_cells);
  EXPECT_EQ(m.seen_truth_cells, m.truth_occupied_cells);
  EXPECT_DOUBLE_EQ(*m.precision, 1.0);
  EXPECT_DOUBLE_EQ(*m.recall, 1.0);
  EXPECT_DOUBLE_EQ(*m.f1, 1.0);
  EXPECT_DOUBLE_EQ(*m.ghost_share, 0.0);
}

TEST(MapMetricsTest, WallShiftedByThreeCellsIsMissedButNoGhost) {
  // A vertical wall in column 50 of a fully observed image; the estimate has it in column 53.
  OccupancyImage truth = FreeImage(100, 60, 0.05);
  OccupancyImage shifted = truth;
  for (int r = 0; r < truth.height; ++r) {
    Set(truth, 50, r, OccupancyImage::kOccupied);
    Set(shifted, 53, r, OccupancyImage::kOccupied);
  }
  const MapMetrics m = ComputeMapMetrics(shifted, truth, Pose2{});
  EXPECT_EQ(m.truth_occupied_cells, 60u);
  EXPECT_EQ(m.seen_truth_cells, 60u);
  EXPECT_DOUBLE_EQ(*m.precision, 0.0);
  EXPECT_DOUBLE_EQ(*m.recall, 0.0);
  EXPECT_DOUBLE_EQ(*m.f1, 0.0);
  EXPECT_DOUBLE_EQ(*m.ghost_share, 0.0);  // 3 cells is not more than 6
  // Two cells off is still a match; seven cells off is a ghost.
  OccupancyImage near = FreeImage(100, 60, 0.05);
  OccupancyImage far = near;
  for (int r = 0; r < truth.height; ++r) {
    Set(near, 52, r, OccupancyImage::kOccupied);
    Set(far, 57, r, OccupancyImage::kOccupied);
  }
  EXPECT_DOUBLE_EQ(*ComputeMapMetrics(near, truth, Pose2{}).f1, 1.0);
  EXPECT_DOUBLE_EQ(*ComputeMapMetrics(far, truth, Pose2{}).ghost_share, 1.0);
  // The alignment moves the shifted map back onto the truth.
  EXPECT_DOUBLE_EQ(*ComputeMapMetrics(shifted, truth, Pose2{-0.15, 0.0, 0.0}).f1, 1.0);
}

TEST(MapMetricsTest, RecallCountsOnlyWallsTheEstimateSaw) {
  const OccupancyImage room = Room();
  OccupancyImage half = room;
  // The estimate saw only the left half (columns < 50); the right is unknown.
  for (int r = 0; r < half.height; ++r) {
    for (int c = 50; c < half.width; ++c) Set(half, c, r, OccupancyImage::kUnknown);
  }
  // And it missed the pillar, which it saw as free space.
  for (int c = 40; c < 45; ++c) {
    for (int r = 30; r < 35; ++r) Set(half, c, r, OccupancyImage::kFree);
  }
  const MapMetrics m = ComputeMapMetrics(half, room, Pose2{});
  EXPECT_DOUBLE_EQ(*m.precision, 1.0);
  // Seen: true wall cells within 2 cells of a known estimate cell (columns < 52), i.e. the
  // top and bottom walls in columns 0..51, the left wall, and the 5 x 5 pillar.
  const std::size_t seen = 2 * 52 + 78 + 25;
  EXPECT_EQ(m.seen_truth_cells, seen);
  // Recalled: all of those but the pillar's 25 cells.
  EXPECT_EQ(m.recalled_cells, seen - 25);
  EXPECT_NEAR(*m.recall, static_cast<double>(seen - 25) / static_cast<double>(seen), 1e-12);
}

// A true wall with a solid 5 x 5 pillar: the laser's endpoints (placed by the truth) lie on
// the left wall's face only. Seen are the true cells within 1.5 cells of an endpoint, whatever
// the estimate's coverage; beams traced through free space past the pillar do not make its
// inside or the far walls "seen".
TEST(MapMetricsTest, RecallFromTrueEndpointsCountsOnlyTheWallsTheLaserHit) {
  const OccupancyImage room = Room();
  // One endpoint on the left wall (column 0) in each row 10..69, 2 cm inside the wall cell.
  std::vector<Point2> endpoints;
  for (int r = 10; r < 70; ++r) {
    const Point2 centre = CellCenter(room, 0, r);
    endpoints.push_back({centre.x - 0.02, centre.y});
  }
  // The estimate maps the left wall and nothing else, and knows the whole room as free.
  OccupancyImage estimate = FreeImage(room.width, room.height, room.resolution_m,
                                      room.origin_x_m, room.origin_y_m);
  for (int r = 0; r < room.height; ++r) Set(estimate, 0, r, OccupancyImage::kOccupied);
  const MapMetrics m = ComputeMapMetrics(estimate, room, Pose2{}, {}, endpoints);
  EXPECT_TRUE(m.seen_from_endpoints);
  // Rows 9..70 of column 0 (the endpoints' rows plus one either side), and column 1 is free.
  EXPECT_EQ(m.seen_truth_cells, 62u);
  EXPECT_EQ(m.recalled_cells, 62u);
  EXPECT_DOUBLE_EQ(*m.recall, 1.0);
  EXPECT_DOUBLE_EQ(*m.precision, 1.0);
  // The coverage rule counts every true cell near a known cell: all walls and the pillar.
  const MapMetrics coverage = ComputeMapMetrics(estimate, room, Pose2{});
  EXPECT_FALSE(coverage.seen_from_endpoints);
  EXPECT_EQ(coverage.seen_truth_cells, coverage.truth_occupied_cells);
  EXPECT_LT(*coverage.recall, 0.5);
  // An estimate that misses the wall the laser hit scores recall 0 against the endpoints.
  OccupancyImage blank = FreeImage(room.width, room.height, room.resolution_m,
                                   room.origin_x_m, room.origin_y_m);
  for (int c = 0; c < room.width; ++c) Set(blank, c, 0, OccupancyImage::kOccupied);
  const MapMetrics missed = ComputeMapMetrics(blank, room, Pose2{}, {}, endpoints);
  EXPECT_EQ(missed.seen_truth_cells, 62u);
  EXPECT_EQ(missed.recalled_cells, 0u);
  EXPECT_DOUBLE_EQ(*missed.recall, 0.0);
}

TEST(MapMetricsTest, ScanEndpointsPlaceReturnsByPoseAndMounting) {
  LaserScan scan;
  scan.ranges_m = {1.0, std::numeric_limits<double>::quiet_NaN(), 2.0};
  scan.start_angle_rad = -std::numbers::pi / 2;
  scan.angle_increment_rad = std::numbers::pi / 2;
  scan.max_range_m = 8.0;
  scan.robot_T_laser = Pose2{0.25, 0.0, 0.0};
  const std::vector<LaserScan> scans{scan};
  const std::vector<Pose2> poses{Pose2{1.0, 2.0, std::numbers::pi / 2}};
  const std::vector<Point2> points = ScanEndpoints(scans, poses);
  ASSERT_EQ(points.size(), 2u);  // the NaN reading has no endpoint
  // The laser sits at (1, 2.25) facing +y: beam 0 points to the robot's right (world +x),
  // beam 2 to its left (world -x).
  EXPECT_NEAR(points[0].x, 2.0, 1e-12);
  EXPECT_NEAR(points[0].y, 2.25, 1e-12);
  EXPECT_NEAR(points[1].x, -1.0, 1e-12);
  EXPECT_NEAR(points[1].y, 2.25, 1e-12);
  EXPECT_THROW(ScanEndpoints(scans, std::vector<Pose2>{}), std::invalid_argument);
}

TEST(MapMetricsTest, DifferentResolutionAndOriginWithAlignment) {
  const OccupancyImage room = Room();
  // The estimate at 10 cm cells (2 x 2 truth cells each, occupied if any is), in a map frame
  // whose origin is elsewhere and turned by 90 degrees against the world.
  OccupancyImage coarse = FreeImage(50, 40, 0.10, room.origin_x_m, room.origin_y_m);
  for (int r = 0; r < room.height; ++r) {
    for (int c = 0; c < room.width; ++c) {
      if (IsOccupied(room, c, r)) Set(coarse, c / 2, r / 2, OccupancyImage::kOccupied);
    }
  }
  const MapMetrics same_frame = ComputeMapMetrics(coarse, room, Pose2{});
  EXPECT_DOUBLE_EQ(*same_frame.precision, 1.0);
  EXPECT_DOUBLE_EQ(*same_frame.recall, 1.0);
  // Express the coarse map in a frame turned by 90 degrees and moved: the alignment brings it
  // back.
  const Pose2 world_T_map{1.5, -0.5, std::numbers::pi / 2};
  const Pose2 map_T_image = world_T_map.Inverse() * Pose2{coarse.origin_x_m, coarse.origin_y_m, 0.0};
  OccupancyImage moved = coarse;
  moved.origin_x_m = map_T_image.x;
  moved.origin_y_m = map_T_image.y;
  moved.origin_yaw_rad = map_T_image.theta;
  const MapMetrics aligned = ComputeMapMetrics(moved, room, world_T_map);
  EXPECT_NEAR(*aligned.precision, 1.0, 1e-12);
  EXPECT_NEAR(*aligned.recall, 1.0, 1e-12);
  EXPECT_LT(*ComputeMapMetrics(moved, room, Pose2{}).f1, 0.2);
}

TEST(MapMetricsTest, EmptyEstimateHasNoPrecisionAndBadImagesThrow) {
  const OccupancyImage room = Room();
  OccupancyImage unknown = FreeImage(10, 10, 0.05);
  unknown.pixels.assign(unknown.pixels.size(), OccupancyImage::kUnknown);
  const MapMetrics m = ComputeMapMetrics(unknown, room, Pose2{});
  EXPECT_FALSE(m.precision);
  EXPECT_FALSE(m.recall);
  EXPECT_FALSE(m.f1);
  EXPECT_THROW(ComputeMapMetrics(OccupancyImage{}, room, Pose2{}), std::invalid_argument);
}

TEST(CrispnessTest, EndpointDistancesToTheNearestWall) {
  // A wall in column 40 (x in [2.0, 2.05)), map origin at 0.
  OccupancyImage map = FreeImage(80, 40, 0.05, 0.0, -1.0);
  for (int r = 0; r < map.height; ++r) Set(map, 40, r, OccupancyImage::kOccupied);
  LaserScan scan;
  scan.max_range_m = 8.0;
  scan.start_angle_rad = 0.0;
  scan.angle_increment_rad = 0.1;
  // Beam 0 ends in the wall cell; beam 1 (0.1 rad) at 1.5 m is 10 cells short of it; beam 2 is
  // a no return; beam 3 ends outside the map.
  scan.ranges_m = {2.01, 0.0, 8.0, 0.0};
  scan.ranges_m[1] = 1.5 / std::cos(0.1);  // x = 1.5: cell 30, 10 cells from column 40
  scan.ranges_m[3] = 6.0;
  const std::vector<LaserScan> scans = {scan};
  const std::vector<Pose2> poses = {Pose2{0.0, 0.0, 0.0}};
  const CrispnessResult c = ComputeCrispness(map, scans, poses);
  EXPECT_EQ(c.endpoints, 2u);
  EXPECT_EQ(c.no_return, 1u);
  EXPECT_EQ(c.outside_map, 1u);
  EXPECT_NEAR(*c.mean_m, 0.25, 1e-12);
  EXPECT_NEAR(*c.median_m, 0.25, 1e-12);
  // The laser mounted 0.5 m ahead: the first beam now ends 0.5 m past the wall.
  std::vector<LaserScan> mounted = scans;
  mounted[0].robot_T_laser = Pose2{0.5, 0.0, 0.0};
  mounted[0].ranges_m = {1.5};
  const CrispnessResult m = ComputeCrispness(map, mounted, poses);
  EXPECT_NEAR(*m.mean_m, 0.0, 1e-12);
  EXPECT_THROW(ComputeCrispness(map, scans, std::vector<Pose2>{}), std::invalid_argument);
}

}  // namespace
}  // namespace dpeval
