// Unit tests of the laser penetration model against hand-computed values (DESIGN.md section 5).

#include "dpslam/filter/penetration_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace dpslam {
namespace {

struct Visit {
  int cx, cy;
  double t0, t1;
};

std::vector<Visit> Walk(double x0, double y0, double angle, double length) {
  std::vector<Visit> visits;
  WalkRay(x0, y0, std::cos(angle), std::sin(angle), length, [&](int cx, int cy, double a, double b) {
    visits.push_back({cx, cy, a, b});
    return true;
  });
  return visits;
}

// A lookup over a fixed std::map of cells; unseen cells return nullptr.
struct MapLookup {
  std::map<std::pair<int, int>, CellStats> cells;
  const CellStats* operator()(int cx, int cy) const {
    const auto it = cells.find({cx, cy});
    return it == cells.end() ? nullptr : &it->second;
  }
};

BeamModel DefaultModel() { return BeamModel(LaserModelOptions{}); }

TEST(WalkRayTest, AxisAlignedRayVisitsEachCellWithItsChord) {
  const auto v = Walk(0.5, 0.5, 0.0, 3.0);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].cx, 0);
  EXPECT_DOUBLE_EQ(v[0].t1, 0.5);
  EXPECT_EQ(v[1].cx, 1);
  EXPECT_DOUBLE_EQ(v[1].t1 - v[1].t0, 1.0);
  EXPECT_EQ(v[3].cx, 3);
  EXPECT_DOUBLE_EQ(v[3].t0, 2.5);
  EXPECT_DOUBLE_EQ(v[3].t1, 3.0);
  for (const Visit& visit : v) EXPECT_EQ(visit.cy, 0);
}

TEST(WalkRayTest, NegativeDirectionCrossesIntoNegativeCells) {
  const auto v = Walk(0.5, 0.5, M_PI, 2.0);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1].cx, -1);
  EXPECT_EQ(v[2].cx, -2);
  EXPECT_DOUBLE_EQ(v[2].t1, 2.0);
}

TEST(WalkRayTest, DiagonalRayChordLengthsMatchHandComputation) {
  // From (0.5, 0.25) at 45 degrees: x = 0.5 + t/sqrt2, y = 0.25 + t/sqrt2. Grid lines are met
  // at x = 1 (t = 0.5 sqrt2), y = 1 (0.75 sqrt2), x = 2 (1.5 sqrt2), y = 2 (1.75 sqrt2), ...
  const double r2 = std::sqrt(2.0);
  const auto v = Walk(0.5, 0.25, M_PI / 4.0, 2.4 * r2);
  ASSERT_EQ(v.size(), 5u);
  const int cells[5][2] = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {2, 2}};
  const double exits[5] = {0.5 * r2, 0.75 * r2, 1.5 * r2, 1.75 * r2, 2.4 * r2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(v[i].cx, cells[i][0]) << i;
    EXPECT_EQ(v[i].cy, cells[i][1]) << i;
    EXPECT_NEAR(v[i].t1, exits[i], 1e-12) << i;
  }
  EXPECT_NEAR(v[1].t1 - v[1].t0, 0.25 * r2, 1e-12);  // short chord, corner clipped
  EXPECT_NEAR(v[2].t1 - v[2].t0, 0.75 * r2, 1e-12);  // long chord
}

TEST(WalkRayTest, MatchesANaiveStepperOnRandomRays) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> pos(-20.0, 20.0);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    const double x0 = pos(prng), y0 = pos(prng), a = ang(prng);
    const double length = 15.0;
    std::map<std::pair<int, int>, double> exact;
    double total = 0.0;
    double last_t = 0.0;
    for (const Visit& v : Walk(x0, y0, a, length)) {
      EXPECT_NEAR(v.t0, last_t, 1e-9);
      last_t = v.t1;
      exact[{v.cx, v.cy}] += v.t1 - v.t0;
      total += v.t1 - v.t0;
    }
    EXPECT_NEAR(total, length, 1e-9);
    std::map<std::pair<int, int>, double> naive;
    const double dt = 1e-4;
    for (double t = dt / 2; t < length; t += dt) {
      naive[{static_cast<int>(std::floor(x0 + t * std::cos(a))),
             static_cast<int>(std::floor(y0 + t * std::sin(a)))}] += dt;
    }
    for (const auto& [cell, chord] : naive) {
      ASSERT_TRUE(exact.count(cell)) << "naive stepper visited a cell the walk skipped";
      EXPECT_NEAR(exact[cell], chord, 2e-3);
    }
  }
}

// Blocks are "free" by a hash of their coordinates, about one in `one_in`.
bool HashedFreeBlock(int cx, int cy, unsigned one_in) {
  const unsigned bx = static_cast<unsigned>(cx >> kFreeBlockShift);
  const unsigned by = static_cast<unsigned>(cy >> kFreeBlockShift);
  return ((bx * 2654435761u) ^ (by * 40503u + 977u)) % one_in != 0;
}

// Rays {x0, y0, dir_x, dir_y, length} that start anywhere, on grid lines and block corners,
// along the axes and the diagonals (whose exact direction (h, h) meets grid corners, where the
// walk's tie rule decides).
std::vector<std::array<double, 5>> AwkwardRays(int random_count) {
  std::vector<std::array<double, 5>> rays;
  std::mt19937 prng(7);
  std::uniform_real_distribution<double> pos(-40.0, 40.0);
  std::uniform_real_distribution<double> ang(-M_PI, M_PI);
  std::uniform_real_distribution<double> len(0.0, 60.0);
  for (int i = 0; i < random_count; ++i) {
    const double a = ang(prng);
    rays.push_back({pos(prng), pos(prng), std::cos(a), std::sin(a), len(prng)});
  }
  const double h = std::sqrt(0.5);
  const double directions[8][2] = {{1, 0}, {0, 1},  {-1, 0}, {0, -1},
                                   {h, h}, {-h, h}, {h, -h}, {-h, -h}};
  const double starts[5][2] = {{8.0, -16.0}, {3.5, 7.0}, {-0.25, 0.5}, {0.5, 0.5}, {-7.5, 4.5}};
  for (const auto& [dx, dy] : directions) {
    for (const auto& [x0, y0] : starts) rays.push_back({x0, y0, dx, dy, 50.0});
  }
  return rays;
}

TEST(WalkRayTest, SkippingFreeBlocksLeavesOutExactlyTheirCells) {
  for (unsigned one_in : {2u, 3u, 10u}) {
    for (const auto& [x0, y0, c, s, length] : AwkwardRays(400)) {
      std::vector<Visit> expected;
      WalkRay(x0, y0, c, s, length, [&](int cx, int cy, double t0, double t1) {
        if (expected.empty() || !HashedFreeBlock(cx, cy, one_in)) {
          expected.push_back({cx, cy, t0, t1});
        }
        return true;
      });
      std::vector<Visit> skipped;
      int asked = 0;
      WalkRay(
          x0, y0, c, s, length,
          [&](int cx, int cy, double t0, double t1) {
            skipped.push_back({cx, cy, t0, t1});
            return true;
          },
          [&](int cx, int cy) {
            ++asked;
            return HashedFreeBlock(cx, cy, one_in);
          });
      ASSERT_EQ(skipped.size(), expected.size()) << x0 << " " << y0 << " " << c << " " << s;
      for (std::size_t i = 0; i < expected.size(); ++i) {
        // The same cells with the very same t: no tolerance.
        EXPECT_EQ(skipped[i].cx, expected[i].cx) << i;
        EXPECT_EQ(skipped[i].cy, expected[i].cy) << i;
        EXPECT_EQ(skipped[i].t0, expected[i].t0) << i;
        EXPECT_EQ(skipped[i].t1, expected[i].t1) << i;
      }
      // Asked once per block entered after the first cell, not once per cell.
      EXPECT_LE(asked, static_cast<int>(2 * length / kFreeBlockSize) + 4);
    }
  }
}

// MapLookup whose free blocks are every block with no stopping cell, as the map's marks say.
struct BlockAwareLookup {
  const MapLookup& map;
  std::map<std::pair<int, int>, bool> free_blocks;
  const CellStats* operator()(int cx, int cy) const { return map(cx, cy); }
  bool StopsNothingInBlock(int cx, int cy) const {
    const auto it = free_blocks.find({cx >> kFreeBlockShift, cy >> kFreeBlockShift});
    return it != free_blocks.end() && it->second;
  }
};

TEST(PenetrationModelTest, SkippingBlocksThatStopNothingGivesTheSameLikelihoodsBitForBit) {
  static_assert(KnowsFreeBlocks<BlockAwareLookup> && !KnowsFreeBlocks<MapLookup>);
  const BeamModel m = DefaultModel();
  std::mt19937 prng(3);
  MapLookup map;
  std::uniform_int_distribution<int> kind(0, 9);
  for (int cx = -80; cx < 80; ++cx) {
    for (int cy = -80; cy < 80; ++cy) {
      const int k = kind(prng);
      if (k == 0) map.cells[{cx, cy}] = CellStats{3.0, 2.0};  // a wall
      if (k >= 3) map.cells[{cx, cy}] = CellStats{6.0, 0.0};  // seen free; the rest unseen
    }
  }
  // Make whole blocks free (seen, no hits) so that some blocks can be skipped.
  for (int bx = -10; bx < 10; ++bx) {
    for (int by = -10; by < 10; ++by) {
      if ((bx + by) % 3 != 0) continue;
      for (int x = 0; x < kFreeBlockSize; ++x) {
        for (int y = 0; y < kFreeBlockSize; ++y) {
          map.cells[{bx * kFreeBlockSize + x, by * kFreeBlockSize + y}] = CellStats{6.0, 0.0};
        }
      }
    }
  }
  BlockAwareLookup aware{map, {}};
  int free_count = 0;
  for (int bx = -12; bx < 12; ++bx) {
    for (int by = -12; by < 12; ++by) {
      bool free = true;
      for (int x = 0; x < kFreeBlockSize; ++x) {
        for (int y = 0; y < kFreeBlockSize; ++y) {
          free = free && StopProbability(map(bx * kFreeBlockSize + x, by * kFreeBlockSize + y),
                                         1.0, m.prior_rate_per_cell) == 0.0;
        }
      }
      aware.free_blocks[{bx, by}] = free;
      free_count += free ? 1 : 0;
    }
  }
  ASSERT_GT(free_count, 100);
  for (const auto& [x0, y0, c, s, length] : AwkwardRays(300)) {
    for (const Beam beam : {Beam{0.0, length, false}, Beam{0.0, m.max_range_cells, true}}) {
      EXPECT_EQ(FullBeamLikelihood(aware, m, x0, y0, c, s, beam),
                FullBeamLikelihood(map, m, x0, y0, c, s, beam));
      EXPECT_EQ(CheapBeamScore(aware, m, x0, y0, c, s, beam),
                CheapBeamScore(map, m, x0, y0, c, s, beam));
    }
  }
}

TEST(PenetrationModelTest, DefaultsAreTheReleasedCodes) {
  const BeamModel m = DefaultModel();
  EXPECT_DOUBLE_EQ(m.variance_cells2, 0.13 * 35 * 0.13 * 35);
  EXPECT_DOUBLE_EQ(m.max_range_cells, 7.95 * 35);
  EXPECT_DOUBLE_EQ(m.prior_rate_per_cell, 1.0 / 280.0);
  EXPECT_DOUBLE_EQ(m.floor, std::exp(-24.0 / (0.13 * 35 * 0.13 * 35)));
}

TEST(PenetrationModelTest, StopProbability) {
  const CellStats empty{10.0, 0.0};
  const CellStats wall{2.0, 4.0};
  EXPECT_EQ(StopProbability(&empty, 1.0, 1.0 / 280), 0.0);
  EXPECT_DOUBLE_EQ(StopProbability(&wall, 0.5, 1.0 / 280), 1.0 - std::exp(-1.0));
  EXPECT_DOUBLE_EQ(StopProbability(nullptr, 2.0, 1.0 / 280), 1.0 - std::exp(-2.0 / 280));
}

TEST(PenetrationModelTest, BeamThroughEmptyCellsStopsAtAnOpaqueCell) {
  const BeamModel m = DefaultModel();
  MapLookup lookup;
  for (int x = 1; x <= 4; ++x) lookup.cells[{x, 0}] = {10.0, 0.0};  // empty
  lookup.cells[{5, 0}] = {1.0, 1000.0};                             // fully opaque
  // The reading ends in the middle of the opaque cell's chord (4.5 to 5.5 from the start):
  // error 0.
  Beam exact{0.0, 5.0, false};
  EXPECT_DOUBLE_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, exact), 1.0);
  // A reading 2 cells short: the only stop is 2 cells off.
  Beam short_beam{0.0, 3.0, false};
  EXPECT_DOUBLE_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, short_beam),
                   std::exp(-4.0 / (2.0 * m.variance_cells2)));
  // A max-range reading through the opaque cell: nothing passes, the stop is far off: floor.
  Beam max_beam{0.0, m.max_range_cells, true};
  EXPECT_DOUBLE_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, max_beam), m.floor);
  // The cheap window (3.5 before to 3 past the reading) sees the same stop.
  EXPECT_DOUBLE_EQ(CheapBeamScore(lookup, m, 0.5, 0.5, 1.0, 0.0, exact), 1.0);
  EXPECT_EQ(CheapBeamScore(lookup, m, 0.5, 0.5, 1.0, 0.0, max_beam), 1.0);
}

TEST(PenetrationModelTest, ReadingThroughKnownEmptySpaceIsFloored) {
  const BeamModel m = DefaultModel();
  MapLookup lookup;
  for (int x = 1; x <= 40; ++x) lookup.cells[{x, 0}] = {10.0, 0.0};
  Beam beam{0.0, 10.0, false};  // nothing can stop: T_end = 1, likelihood 0 -> floor
  EXPECT_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, beam), m.floor);
  Beam max_beam{0.0, m.max_range_cells, true};  // cells beyond 40 are unknown
  const double value = FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, max_beam);
  EXPECT_GT(value, m.floor);
  EXPECT_LE(value, 1.0);
}

BeamModel UnseenIsUnknownModel() {
  BeamModel m = DefaultModel();
  m.unseen_is_unknown = true;
  return m;
}

// The levels above the scan level (BeamModel::unseen_is_unknown): unseen cells are no evidence.
TEST(PenetrationModelTest, UnseenIsUnknownLetsNoReturnBeamsThroughUnseenCellsFreely) {
  const BeamModel m = UnseenIsUnknownModel();
  MapLookup lookup;
  const Beam max_beam{0.0, m.max_range_cells, true};
  // Nothing seen: the beam passes with probability 1, wherever it starts (with the prior it is
  // exp(-277.75 / 280), and higher the fewer unseen cells it crosses).
  EXPECT_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, max_beam), 1.0);
  EXPECT_EQ(FullBeamLikelihood(lookup, m, 30.5, 0.5, 1.0, 0.0, max_beam), 1.0);
  // Seen cells still count: a half-transparent cell (stop probability 1 - exp(-1)) on the way.
  lookup.cells[{10, 0}] = {1.0, 1.0};
  EXPECT_DOUBLE_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, max_beam), std::exp(-1.0));
  EXPECT_LT(FullBeamLikelihood(lookup, DefaultModel(), 0.5, 0.5, 1.0, 0.0, max_beam),
            std::exp(-1.0));
}

TEST(PenetrationModelTest, UnseenIsUnknownGivesAReadingInUnseenGroundNoEvidence) {
  const BeamModel m = UnseenIsUnknownModel();
  MapLookup lookup;
  for (int x = 1; x <= 40; ++x) lookup.cells[{x, 0}] = {10.0, 0.0};  // seen empty to x = 40
  // A reading at 60 cells: its ground (40 to 80) is unseen and nothing seen stops the trace.
  const Beam far_beam{0.0, 60.0, false};
  EXPECT_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, far_beam), kNoEvidence);
  EXPECT_EQ(CheapBeamScore(lookup, m, 0.5, 0.5, 1.0, 0.0, far_beam), kNoEvidence);
  // The same reading from 10 cells further back: no evidence either. With the prior it scores
  // about one over the unseen length of its trace, so it changes (unfloored here to show it).
  EXPECT_EQ(FullBeamLikelihood(lookup, m, -9.5, 0.5, 1.0, 0.0, Beam{0.0, 70.0, false}),
            kNoEvidence);
  BeamModel prior = DefaultModel();
  prior.floor = 0.0;
  EXPECT_NE(FullBeamLikelihood(lookup, prior, 0.5, 0.5, 1.0, 0.0, far_beam),
            FullBeamLikelihood(lookup, prior, -9.5, 0.5, 1.0, 0.0, Beam{0.0, 70.0, false}));
  // A reading at 10 cells, in ground seen empty to 20 cells past it: it contradicts the map,
  // floored as without the flag, although unseen ground lies further on (past the cutoff).
  const Beam near_beam{0.0, 10.0, false};
  EXPECT_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, near_beam), m.floor);
  // A reading at 30 cells: unseen ground (past 40) is within 20 cells of it: no evidence.
  EXPECT_EQ(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, Beam{0.0, 30.0, false}),
            kNoEvidence);
}

TEST(PenetrationModelTest, UnseenIsUnknownScoresSeenWallsAsWithoutIt) {
  MapLookup lookup;
  for (int x = 1; x <= 4; ++x) lookup.cells[{x, 0}] = {10.0, 0.0};
  lookup.cells[{5, 0}] = {1.0, 1000.0};  // opaque; the cells past it are unseen
  for (const double range : {5.0, 3.0, 7.0}) {
    const Beam beam{0.0, range, false};
    EXPECT_EQ(FullBeamLikelihood(lookup, UnseenIsUnknownModel(), 0.5, 0.5, 1.0, 0.0, beam),
              FullBeamLikelihood(lookup, DefaultModel(), 0.5, 0.5, 1.0, 0.0, beam))
        << range;
  }
}

// The closed form of a max-range beam through unseen cells from x = 0.5 (cells 1..278: chord
// 1 up to 277, 0.75 for cell 278), each cell's stop compared with the reading at s_i.
double MaxRangeClosedForm(const BeamModel& m, bool at_exit) {
  const double r = m.max_range_cells;  // 278.25 cells
  const double q = 1.0 / 280.0;
  double through = 1.0, eval = 0.0;
  for (int i = 1; i <= 278; ++i) {
    const double enter = i - 0.5;
    const double exit = i < 278 ? i + 0.5 : 278.25;
    const double s_i = at_exit ? exit : 0.5 * (enter + exit);
    const double p = through * (1.0 - std::exp(-q * (exit - enter)));
    if (std::fabs(s_i - r) < 20.0) {
      eval += p * std::exp(-(s_i - r) * (s_i - r) / (2.0 * m.variance_cells2));
    }
    through -= p;
  }
  EXPECT_NEAR(through, std::exp(-277.75 / 280.0), 1e-12);
  return eval + through;
}

TEST(PenetrationModelTest, MaxRangeBeamThroughUnknownCellsMatchesClosedForm) {
  const BeamModel m = DefaultModel();
  ASSERT_FALSE(m.score_at_cell_exit);  // the default compares the chord's middle
  MapLookup lookup;  // nothing seen
  const Beam beam{0.0, m.max_range_cells, true};
  EXPECT_NEAR(FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, beam),
              MaxRangeClosedForm(m, false), 1e-12);
}

TEST(PenetrationModelTest, ScoreAtCellExitMatchesTheReleasedCodesClosedForm) {
  LaserModelOptions options;
  options.score_at_cell_exit = true;
  const BeamModel m(options);
  MapLookup lookup;
  const Beam beam{0.0, m.max_range_cells, true};
  const double at_exit = FullBeamLikelihood(lookup, m, 0.5, 0.5, 1.0, 0.0, beam);
  EXPECT_NEAR(at_exit, MaxRangeClosedForm(m, true), 1e-12);
  EXPECT_NE(at_exit, FullBeamLikelihood(lookup, DefaultModel(), 0.5, 0.5, 1.0, 0.0, beam));
}

// A wall whose surface lies anywhere inside its cell: scored at the chord's middle, the pose
// that explains a reading best is on average the true one; scored at the exit it is half a
// cell closer to the wall (the bias score_at_cell_exit documents).
TEST(PenetrationModelTest, MiddleOfChordIsUnbiasedForASurfaceInsideTheCell) {
  for (const bool at_exit : {false, true}) {
    LaserModelOptions options;
    options.score_at_cell_exit = at_exit;
    options.sigma_m = 0.5 / options.cells_per_m;  // half a cell
    const BeamModel m(options);
    MapLookup lookup;
    lookup.cells[{10, 0}] = CellStats{1.0, 1000.0};  // opaque cell 10: [10, 11)
    for (int x = 1; x < 10; ++x) lookup.cells[{x, 0}] = CellStats{100.0, 0.0};  // seen empty
    double bias_sum = 0.0;
    const int surfaces = 20;
    for (int k = 0; k < surfaces; ++k) {
      const double surface = 10.0 + (k + 0.5) / surfaces;  // where the true wall is
      // The laser truly sits at x = 0.5; try positions around it and keep the best.
      double best_x = 0.0, best = -1.0;
      for (int j = -100; j <= 100; ++j) {
        const double x0 = 0.5 + j * 0.01;
        const Beam beam{0.0, surface - 0.5, false};
        const double v = FullBeamLikelihood(lookup, m, x0, 0.5, 1.0, 0.0, beam);
        if (v > best) best = v, best_x = x0;
      }
      bias_sum += best_x - 0.5;
    }
    const double mean_bias = bias_sum / surfaces;
    if (at_exit) {
      EXPECT_NEAR(mean_bias, 0.5, 0.05);
    } else {
      EXPECT_NEAR(mean_bias, 0.0, 0.05);
    }
  }
}

TEST(PenetrationModelTest, MapUpdateAddsChordsAndOneHitAtTheEnd) {
  const BeamModel m = DefaultModel();
  std::vector<std::tuple<int, int, double, bool>> updates;
  auto record = [&](int cx, int cy, double chord, bool hit) {
    updates.emplace_back(cx, cy, chord, hit);
  };
  TraceBeamUpdate(m, 0.5, 0.5, 1.0, 0.0, Beam{0.0, 3.2, false}, record);
  ASSERT_EQ(updates.size(), 3u);  // the sensor's own cell is skipped
  EXPECT_EQ(updates[0], std::make_tuple(1, 0, 1.0, false));
  EXPECT_EQ(updates[1], std::make_tuple(2, 0, 1.0, false));
  EXPECT_EQ(std::get<0>(updates[2]), 3);
  EXPECT_NEAR(std::get<2>(updates[2]), 0.7, 1e-12);
  EXPECT_TRUE(std::get<3>(updates[2]));

  updates.clear();
  TraceBeamUpdate(m, 0.5, 0.5, 0.0, 1.0, Beam{0.0, m.max_range_cells, true}, record);
  ASSERT_EQ(updates.size(), 278u);
  for (const auto& u : updates) EXPECT_FALSE(std::get<3>(u)) << "max range adds free space only";
}

TEST(PenetrationModelTest, FirstEntryStartsFromThePriorDistance) {
  CellStats stats = StartingStats(nullptr, 4.0);
  AddObservation(stats, 0.7, true);
  EXPECT_EQ(stats, (CellStats{4.7, 1.0}));
  const CellStats seen{12.0, 2.0};
  CellStats next = StartingStats(&seen, 4.0);
  AddObservation(next, 1.0, false);
  EXPECT_EQ(next, (CellStats{13.0, 2.0}));
}

TEST(PenetrationModelTest, OccupancyUsesTheObservationsWithoutThePrior) {
  // Two hits over 1.0 cell of observed distance (5.0 - the 4-cell prior).
  EXPECT_DOUBLE_EQ(OccupancyProbability(CellStats{5.0, 2.0}, 4.0), 1.0 - std::exp(-2.0));
  EXPECT_EQ(OccupancyProbability(CellStats{25.0, 0.0}, 4.0), 0.0);
  EXPECT_EQ(OccupancyProbability(CellStats{4.0, 1.0}, 4.0), 1.0);  // a hit on a cell corner
  // A wall cell hit once (half a cell) is occupied for map_server (>= 0.65); a cell crossed 20
  // times and hit once is free (<= 0.196).
  EXPECT_GE(OccupancyProbability(CellStats{4.5, 1.0}, 4.0), 0.65);
  EXPECT_LE(OccupancyProbability(CellStats{24.5, 1.0}, 4.0), 0.196);
}

TEST(PenetrationModelTest, PrepareBeamsTurnsNoReturnsIntoMaxRangeBeams) {
  LaserScan scan;
  scan.max_range_m = 8.18;
  scan.ranges_m = {1.0, 8.18, 7.96, std::nan(""), 0.0, 2.0};
  LaserModelOptions options;
  const auto beams = PrepareBeams(scan, options);
  ASSERT_EQ(beams.size(), 6u);
  EXPECT_FALSE(beams[0].no_return);
  EXPECT_DOUBLE_EQ(beams[0].range_cells, 35.0);
  for (int i = 1; i < 5; ++i) EXPECT_TRUE(beams[i].no_return) << i;
  EXPECT_FALSE(beams[5].no_return);
  EXPECT_DOUBLE_EQ(beams[5].angle_rad, scan.BeamAngle(5));
}

TEST(PenetrationModelTest, PrepareBeamsThinsOverTheWholeFieldOfView) {
  LaserScan scan;
  scan.ranges_m.assign(361, 2.0);
  scan.angle_increment_rad = std::numbers::pi / 360.0;
  LaserModelOptions options;  // max_beams 180
  const auto beams = PrepareBeams(scan, options);
  ASSERT_EQ(beams.size(), 180u);  // every second beam, 0 to 358 (of 0 to 360)
  EXPECT_DOUBLE_EQ(beams.front().angle_rad, -std::numbers::pi / 2.0);
  EXPECT_NEAR(beams.back().angle_rad, std::numbers::pi / 2.0 - std::numbers::pi / 180.0, 1e-12);
  options.max_beams = 181;
  const auto all_degrees = PrepareBeams(scan, options);
  ASSERT_EQ(all_degrees.size(), 181u);  // first and last
  EXPECT_NEAR(all_degrees.back().angle_rad, std::numbers::pi / 2.0, 1e-12);
  for (std::size_t k = 1; k < beams.size(); ++k) {
    EXPECT_NEAR(beams[k].angle_rad - beams[k - 1].angle_rad, std::numbers::pi / 180.0, 1e-12);
  }
}

TEST(PenetrationModelTest, ResolveLaserSigmaByLogFormatOrGiven) {
  LaserModelOptions options;
  const ResolvedLaserSigma native = ResolveLaserSigma(options, LaserMessageKind::kNative);
  EXPECT_EQ(native.sigma_m, 0.13);  // the released code's LOW_VARIANCE, for the Duke robot
  EXPECT_EQ(native.source, "duke (DP-SLAM native log)");
  for (LaserMessageKind kind : {LaserMessageKind::kFlaser, LaserMessageKind::kRobotLaser1}) {
    const ResolvedLaserSigma other = ResolveLaserSigma(options, kind);
    EXPECT_DOUBLE_EQ(other.sigma_m, 0.02 + 1.0 / 35.0);  // the laser's noise plus a cell
    EXPECT_EQ(other.source, "laser noise 0.02 m + 1 cell");
  }
  options.cells_per_m = 10.0;  // a coarser grid: a wider sigma
  EXPECT_DOUBLE_EQ(ResolveLaserSigma(options, LaserMessageKind::kFlaser).sigma_m, 0.12);
  options.sigma_source = LaserSigmaSource::kGiven;
  options.sigma_m = 0.3;
  for (LaserMessageKind kind :
       {LaserMessageKind::kFlaser, LaserMessageKind::kRobotLaser1, LaserMessageKind::kNative}) {
    EXPECT_EQ(ResolveLaserSigma(options, kind).sigma_m, 0.3);
    EXPECT_EQ(ResolveLaserSigma(options, kind).source, "given");
  }
}

TEST(PenetrationModelTest, SelectBeamsKnownCounts) {
  LaserModelOptions options;  // max_beams 180, beam_stride 1
  struct Case {
    std::size_t n, stride, count, last;
    BeamSelection::Reason reason;
  };
  using R = BeamSelection::Reason;
  // 181 beams: the released code's 180, all but the last; the other counts thinned evenly.
  for (const Case& c : {Case{180, 1, 180, 179, R::kAll}, Case{181, 1, 180, 179, R::kMaxBeams},
                        Case{250, 2, 125, 248, R::kMaxBeams}, Case{360, 2, 180, 358, R::kMaxBeams},
                        Case{361, 2, 180, 358, R::kMaxBeams}, Case{541, 3, 180, 537, R::kMaxBeams},
                        Case{721, 4, 180, 716, R::kMaxBeams},
                        Case{1081, 6, 180, 1074, R::kMaxBeams}, Case{1, 1, 1, 0, R::kAll}}) {
    const BeamSelection s = SelectBeams(c.n, options);
    EXPECT_EQ(s.first, 0u) << c.n;
    EXPECT_EQ(s.stride, c.stride) << c.n;
    EXPECT_EQ(s.count, c.count) << c.n;
    EXPECT_EQ(s.last(), c.last) << c.n;
    EXPECT_EQ(s.reason, c.reason) << c.n;
  }
  EXPECT_EQ(SelectBeams(0, options).count, 0u);
  options.max_beams = 181;
  const BeamSelection whole = SelectBeams(361, options);
  EXPECT_EQ(whole.count, 181u);
  EXPECT_EQ(whole.last(), 360u);
  options.beam_stride = 2;
  const BeamSelection strided = SelectBeams(181, options);
  EXPECT_EQ(strided.stride, 2u);
  EXPECT_EQ(strided.count, 91u);
  EXPECT_EQ(strided.reason, BeamSelection::Reason::kStride);
}

// Property: for any count and limit, the selection starts at the first beam, keeps at most
// max_beams at an even stride, uses the smallest stride that leaves at most max_beams + 1 (so it
// never thins more than needed), and leaves less than two strides unused at the end.
TEST(PenetrationModelTest, SelectBeamsPropertiesOverRandomCounts) {
  std::mt19937 prng(42);
  for (int trial = 0; trial < 2000; ++trial) {
    LaserModelOptions options;
    options.max_beams = 1 + prng() % 400;
    options.beam_stride = 1 + prng() % 3;
    const std::size_t n = 1 + prng() % 2000;
    const BeamSelection s = SelectBeams(n, options);
    ASSERT_EQ(s.first, 0u);
    ASSERT_LE(s.count, options.max_beams);
    ASSERT_GE(s.stride, options.beam_stride);
    ASSERT_LT(s.last(), n);
    ASSERT_LT(n - 1 - s.last(), 2 * s.stride);  // the whole field of view but the end
    if ((n - 1) % s.stride == 0 && (n - 1) / s.stride < options.max_beams) {
      ASSERT_EQ(s.last(), n - 1);
    }
    if (s.stride > options.beam_stride) {  // one less would leave too many beams
      ASSERT_GT((n - 1) / (s.stride - 1) + 1, options.max_beams + 1) << "thinned too much";
    }
  }
}

}  // namespace
}  // namespace dpslam
