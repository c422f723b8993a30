// Tests of the ancestry-tree map and observation cache (paper sections 3.1-3.5).

#include "dpslam/filter/ancestry_map.hpp"

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <string>
#include <utility>

namespace dpslam {
namespace {

using NodeId = AncestryMap::NodeId;
using CellMap = std::map<std::pair<int, int>, CellStats>;

// Applies one observation to a plain map copy the way the filter's reference does.
void Apply(CellMap& map, int cx, int cy, double chord, bool hit) {
  auto it = map.find({cx, cy});
  if (it == map.end()) it = map.emplace(std::make_pair(cx, cy), StartingStats(nullptr, 4.0)).first;
  AddObservation(it->second, chord, hit);
}

TEST(AncestryMapTest, CellSeenByEveryParticleAndCellSeenByNone) {
  AncestryMap map(3, 4.0);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  map.Observe(0, 10, -3, 1.0, true);
  std::vector<NodeId> leaves = {map.AddChild(root), map.AddChild(root), map.AddChild(root)};
  map.BeginEpoch(leaves);
  for (std::size_t p = 0; p < 3; ++p) {
    const CellStats* seen = map.View(p, 10, -3);
    ASSERT_NE(seen, nullptr);
    EXPECT_EQ(*seen, (CellStats{5.0, 1.0}));
    EXPECT_EQ(map.View(p, 11, -3), nullptr);          // inside an allocated tile
    EXPECT_EQ(map.View(p, 100000, 100000), nullptr);  // far outside: no allocation
  }
  EXPECT_EQ(map.CheckInvariants(leaves), "");
}

TEST(AncestryMapTest, MemoryCountsTheTilesEntriesAndBlocksItHolds) {
  AncestryMap map(2, 4.0);
  EXPECT_EQ(map.Memory().tiles, 0u);
  EXPECT_EQ(map.Memory().live_entries, 0u);
  EXPECT_EQ(map.Memory().entry_blocks, 0u);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  map.Observe(0, 0, 0, 1.0, true);
  map.Observe(0, 1, 0, 1.0, true);
  const AncestryMap::MemoryUse one_tile = map.Memory();
  // One tile: 16-byte cells and a 64-bit word of free-cell marks per 8 x 8 block.
  EXPECT_EQ(one_tile.tiles, 64u * 64u * 16u + 64u * 8u);
  EXPECT_GT(one_tile.live_entries, 0u);
  EXPECT_GE(one_tile.entry_blocks, one_tile.live_entries);
  EXPECT_GT(one_tile.nodes, 0u);
  EXPECT_GT(one_tile.cache_rows, 0u);  // the rows Observe built
  map.Observe(0, 200, 0, 1.0, true);   // a cell of another tile
  const AncestryMap::MemoryUse two_tiles = map.Memory();
  EXPECT_EQ(two_tiles.tiles, 2 * one_tile.tiles);
  EXPECT_EQ(two_tiles.live_entries, 3 * one_tile.live_entries / 2);  // three entries, not two
}

TEST(AncestryMapTest, ChildEntriesShadowTheParentsAndMergeReplacesThem) {
  AncestryMap map(2, 4.0);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  map.Observe(0, 0, 0, 1.0, false);  // root: {5, 0}
  map.Observe(0, 1, 0, 1.0, true);   // root: {5, 1}
  std::vector<NodeId> leaves = {map.AddChild(root), map.AddChild(root)};
  map.BeginEpoch(leaves);
  map.Observe(0, 0, 0, 2.0, true);   // child 0: {7, 1}, shadows the root's
  map.Observe(0, 0, 0, 1.0, false);  // in place: {8, 1}
  map.Observe(1, 2, 0, 0.5, false);  // child 1: new cell {4.5, 0}
  EXPECT_EQ(*map.View(0, 0, 0), (CellStats{8.0, 1.0}));
  EXPECT_EQ(*map.View(1, 0, 0), (CellStats{5.0, 0.0}));
  EXPECT_EQ(map.View(0, 2, 0), nullptr);
  EXPECT_EQ(map.EntryCount(), 4u);
  EXPECT_EQ(map.CheckInvariants(leaves), "");

  // Lineage 1 dies: its entries go, the root is left with one child and merges it.
  map.DeleteLineage(leaves[1]);
  leaves.pop_back();
  map.MergeOnlyChildren(leaves);
  EXPECT_EQ(leaves[0], root);
  EXPECT_EQ(map.NodeCount(), 1u);
  EXPECT_EQ(map.EntryCount(), 2u);  // the baseline: one entry per cell of the lineage
  map.BeginEpoch(leaves);
  EXPECT_EQ(*map.View(0, 0, 0), (CellStats{8.0, 1.0}));
  EXPECT_EQ(*map.View(0, 1, 0), (CellStats{5.0, 1.0}));
  EXPECT_EQ(map.View(0, 2, 0), nullptr);
  EXPECT_EQ(map.CheckInvariants(leaves), "");
}

// A merge finds the parent's entry in each of the child's cells by a scan of the cell or by a
// table of the parent's entries, depending on how many entries the parent and the child hold
// (MergeEntries): both ways must leave the lineage's map as the child saw it, in cells of few
// entries and of many. Some of the child's cells are the parent's and some new. `crowd` more
// leaves observe the child's cells first, so that those cells hold many entries; they and leaf
// 1 keep the root from being merged away.
TEST(AncestryMapTest, MergeKeepsTheLineagesMapWhetherTheParentHoldsMoreOrFewerEntries) {
  struct Case {
    int parent_cells, child_cells, crowd;
  };
  // By scan (the parent is large) and by table, each in small and in crowded cells.
  for (const Case& c : {Case{400, 3, 0}, Case{3, 400, 0}, Case{3, 400, 40}, Case{400, 3, 40}}) {
    SCOPED_TRACE(testing::Message() << c.parent_cells << " parent cells, " << c.child_cells
                                    << " child cells, " << c.crowd << " more leaves");
    const std::size_t particles = 2 + static_cast<std::size_t>(c.crowd);
    AncestryMap map(particles, 4.0);
    const NodeId root = map.CreateRoot();
    map.BeginEpoch({root});
    map.Observe(0, -5, -5, 1.0, true);
    std::vector<NodeId> leaves;
    for (std::size_t p = 0; p < particles; ++p) leaves.push_back(map.AddChild(root));
    map.BeginEpoch(leaves);
    CellMap lineage;
    Apply(lineage, -5, -5, 1.0, true);
    auto child_cell = [](int i) { return std::pair{2 * i % 53, 2 * i / 53}; };
    // The parent (leaf 0) observes its cells; the crowd observes the child's cells.
    for (int i = 0; i < c.parent_cells; ++i) {
      map.Observe(0, i % 37, i / 37, 0.5, i % 3 == 0);
      Apply(lineage, i % 37, i / 37, 0.5, i % 3 == 0);
    }
    map.Observe(1, -5, -5, 1.0, false);
    for (std::size_t p = 2; p < particles; ++p) {
      for (int i = 0; i < c.child_cells; ++i) {
        map.Observe(p, child_cell(i).first, child_cell(i).second, 0.125, false);
      }
    }
    // Leaf 0 gets one child, which observes cells of which about half its parent holds.
    std::vector<NodeId> next = leaves;
    next[0] = map.AddChild(leaves[0]);
    map.BeginEpoch(next);
    for (int i = 0; i < c.child_cells; ++i) {
      const auto [cx, cy] = child_cell(i);
      map.Observe(0, cx, cy, 0.25, i % 2 == 0);
      Apply(lineage, cx, cy, 0.25, i % 2 == 0);
    }
    map.MergeOnlyChildren(next);
    EXPECT_EQ(next[0], leaves[0]);  // the child merged into its parent
    ASSERT_EQ(map.CheckInvariants(next), "");
    map.BeginEpoch(next);
    std::size_t cells = 0;
    map.ForEachCellOfLineage(next[0], [&](int cx, int cy, const CellStats& stats) {
      ++cells;
      EXPECT_EQ(stats, lineage.at({cx, cy})) << cx << ", " << cy;
    });
    EXPECT_EQ(cells, lineage.size());
    for (const auto& [cell, stats] : lineage) {
      const CellStats* view = map.View(0, cell.first, cell.second);
      ASSERT_NE(view, nullptr);
      EXPECT_EQ(*view, stats);
    }
  }
}

// Random trees against per-lineage map copies: views, invariants, and the leak baseline.
TEST(AncestryMapTest, RandomLineagesMatchMapCopiesAndLeaveNoLeaks) {
  std::mt19937 prng(42);
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t max_particles = 8;
    AncestryMap map(max_particles, 4.0);
    std::vector<NodeId> leaves = {map.CreateRoot()};
    std::vector<CellMap> copies(1);
    std::uniform_int_distribution<int> cell(-70, 70);
    for (int iteration = 0; iteration < 30; ++iteration) {
      // Observations of this iteration.
      map.BeginEpoch(leaves);
      for (std::size_t p = 0; p < leaves.size(); ++p) {
        for (int k = 0; k < 40; ++k) {
          const int cx = cell(prng) / 8, cy = cell(prng) / 8;  // overlapping cells
          const double chord = 0.25 * static_cast<double>(1 + prng() % 4);
          const bool hit = prng() % 5 == 0;
          map.Observe(p, cx, cy, chord, hit);
          Apply(copies[p], cx, cy, chord, hit);
        }
      }
      ASSERT_EQ(map.CheckInvariants(leaves), "") << "trial " << trial << " it " << iteration;
      for (std::size_t p = 0; p < leaves.size(); ++p) {
        for (int cx = -9; cx <= 9; ++cx) {
          for (int cy = -9; cy <= 9; ++cy) {
            const auto it = copies[p].find({cx, cy});
            const CellStats* view = map.View(p, cx, cy);
            const auto slow = map.SlowView(leaves[p], cx, cy);
            if (it == copies[p].end()) {
              ASSERT_EQ(view, nullptr);
              ASSERT_FALSE(slow.has_value());
            } else {
              ASSERT_NE(view, nullptr);
              ASSERT_EQ(*view, it->second);
              ASSERT_EQ(*slow, it->second);
            }
          }
        }
      }
      // Resampling: each particle gets 0..3 children, at least one particle survives.
      std::vector<std::size_t> kids(leaves.size());
      std::size_t total = 0;
      for (auto& k : kids) total += (k = prng() % 3);
      if (total == 0) kids[prng() % kids.size()] = 1;
      while (std::accumulate(kids.begin(), kids.end(), std::size_t{0}) > max_particles) {
        for (auto& k : kids) k = k > 0 ? k - 1 : 0;
        if (std::accumulate(kids.begin(), kids.end(), std::size_t{0}) == 0) kids[0] = 1;
      }
      for (std::size_t q = 0; q < leaves.size(); ++q) {
        if (kids[q] == 0) map.DeleteLineage(leaves[q]);
      }
      map.MergeOnlyChildren(leaves);
      std::vector<NodeId> next;
      std::vector<CellMap> next_copies;
      for (std::size_t q = 0; q < leaves.size(); ++q) {
        for (std::size_t c = 0; c < kids[q]; ++c) {
          next.push_back(kids[q] == 1 ? leaves[q] : map.AddChild(leaves[q]));
          next_copies.push_back(copies[q]);
        }
      }
      leaves = std::move(next);
      copies = std::move(next_copies);
      ASSERT_EQ(map.CheckInvariants(leaves), "");
    }
    // All but one lineage die: counts return to the baseline of a single map.
    for (std::size_t q = 1; q < leaves.size(); ++q) map.DeleteLineage(leaves[q]);
    leaves.resize(1);
    map.MergeOnlyChildren(leaves);
    EXPECT_EQ(map.NodeCount(), 1u);
    EXPECT_EQ(map.EntryCount(), copies[0].size());
    ASSERT_EQ(map.CheckInvariants(leaves), "");
    std::size_t cells = 0;
    map.ForEachCellOfLineage(leaves[0], [&](int cx, int cy, const CellStats& stats) {
      ++cells;
      EXPECT_EQ(stats, copies[0].at({cx, cy}));
    });
    EXPECT_EQ(cells, copies[0].size());
    // And the last lineage dying empties the map, free marks included.
    map.DeleteLineage(leaves[0]);
    EXPECT_EQ(map.NodeCount(), 0u);
    EXPECT_EQ(map.EntryCount(), 0u);
    EXPECT_EQ(map.CheckInvariants({}), "");
  }
}

// ParticleView keeps the tile of the last cell and View finds rows by their packed slot: walked
// back and forth across tile borders, into a tile hole and far outside, and over more cells
// than one row chunk holds, both must answer what the tree says (SlowView, no cache).
TEST(AncestryMapTest, ParticleViewAcrossTilesHolesAndRowChunksAgreesWithTheTree) {
  AncestryMap map(3, 4.0);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  // Tiles are 64 cells wide: x in [-70, -1] and [128, 200] on row y = 5 leaves the tile
  // x in [0, 63] of that row unallocated while the grid spans it; y = 300 is another tile row.
  for (int cx = -70; cx <= 200; ++cx) {
    if (cx < 0 || cx >= 128) map.Observe(0, cx, 5, 1.0, cx % 7 == 0);
    if (cx % 3 == 0) map.Observe(0, cx, 300, 0.5, true);
  }
  // More cells than one chunk of rows holds at this width (65536 ints / 3 = 21845 rows).
  for (int cx = 0; cx < 200; ++cx) {
    for (int cy = 400; cy < 520; ++cy) map.Observe(0, cx, cy, 0.25, (cx + cy) % 5 == 0);
  }
  std::vector<NodeId> leaves = {map.AddChild(root), map.AddChild(root), map.AddChild(root)};
  map.BeginEpoch(leaves);
  for (int cx = -70; cx <= 200; cx += 2) map.Observe(1, cx, 5, 2.0, true);  // particle 1 only
  for (int cx = 0; cx < 200; cx += 5) map.Observe(2, cx, 450, 1.0, false);  // particle 2 only
  map.BeginEpoch(leaves);

  std::size_t seen_without_hits = 0;
  auto expect_same = [&](std::size_t p, const AncestryMap::ParticleView& view, int cx, int cy) {
    const CellStats* seen = view(cx, cy);
    const auto slow = map.SlowView(leaves[p], cx, cy);
    ASSERT_EQ(seen != nullptr, slow.has_value()) << "p " << p << " cell " << cx << "," << cy;
    // The likelihood's lookup: the entry where it has hits, kSeenWithoutHits where it has none.
    const CellStats* stop = map.StopViewOf(p)(cx, cy);
    if (seen != nullptr) {
      EXPECT_EQ(*seen, *slow) << "p " << p << " cell " << cx << "," << cy;
      EXPECT_EQ(map.View(p, cx, cy), seen);
      if (slow->hits > 0.0) {
        EXPECT_EQ(stop, seen) << "p " << p << " cell " << cx << "," << cy;
      } else {
        EXPECT_EQ(stop, &AncestryMap::kSeenWithoutHits) << "p " << p << " cell " << cx << "," << cy;
        ++seen_without_hits;
      }
    } else {
      EXPECT_EQ(stop, nullptr) << "p " << p << " cell " << cx << "," << cy;
    }
  };
  for (std::size_t p = 0; p < leaves.size(); ++p) {
    const AncestryMap::ParticleView view = map.ViewOf(p);
    for (int cx = -80; cx <= 210; ++cx) expect_same(p, view, cx, 5);  // through the hole
    for (int cx = 210; cx >= -80; --cx) {                             // back, switching rows
      expect_same(p, view, cx, 300);
      expect_same(p, view, cx, 5);
    }
    expect_same(p, view, 100000, 100000);  // outside the grid
    expect_same(p, view, -100000, 5);
    for (int cx = 0; cx < 200; ++cx) {
      for (int cy = 400; cy < 520; ++cy) expect_same(p, view, cx, cy);
    }
  }
  EXPECT_GT(map.CacheRows(), 21845u);  // the rows did span two chunks
  EXPECT_GT(seen_without_hits, 1000u);    // both kinds of seen cell were checked
  EXPECT_EQ(map.CheckInvariants(leaves), "");
}

// The row marks a particle's entry without hits; Observe keeps the mark true within the epoch:
// a hit added to the particle's own entry, or to a new entry copied from an ancestor's free one,
// clears it, and a miss leaves it.
TEST(AncestryMapTest, TheStopViewsMarkOfACellSeenWithoutHitsFollowsObserve) {
  AncestryMap map(2, 4.0);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  map.Observe(0, 1, 1, 1.0, false);
  map.Observe(0, 2, 1, 1.0, false);
  std::vector<NodeId> leaves = {map.AddChild(root), map.AddChild(root)};
  map.BeginEpoch(leaves);
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(map.StopViewOf(p)(1, 1), &AncestryMap::kSeenWithoutHits);
    EXPECT_EQ(map.StopViewOf(p)(2, 1), &AncestryMap::kSeenWithoutHits);
  }
  map.Observe(0, 1, 1, 0.5, false);  // particle 0's own entry, still no hit
  EXPECT_EQ(map.StopViewOf(0)(1, 1), &AncestryMap::kSeenWithoutHits);
  map.Observe(0, 1, 1, 0.5, true);  // the same entry gets a hit
  ASSERT_NE(map.StopViewOf(0)(1, 1), &AncestryMap::kSeenWithoutHits);
  EXPECT_EQ(*map.StopViewOf(0)(1, 1), (CellStats{6.0, 1.0}));
  map.Observe(1, 2, 1, 1.0, true);  // a new entry for particle 1, from the root's free one
  ASSERT_NE(map.StopViewOf(1)(2, 1), nullptr);
  EXPECT_EQ(*map.StopViewOf(1)(2, 1), (CellStats{6.0, 1.0}));
  // The other particle still sees the root's entries, without hits.
  EXPECT_EQ(map.StopViewOf(1)(1, 1), &AncestryMap::kSeenWithoutHits);
  EXPECT_EQ(map.StopViewOf(0)(2, 1), &AncestryMap::kSeenWithoutHits);
  map.BeginEpoch(leaves);  // rebuilt rows say the same
  EXPECT_EQ(*map.StopViewOf(0)(1, 1), (CellStats{6.0, 1.0}));
  EXPECT_EQ(*map.StopViewOf(1)(2, 1), (CellStats{6.0, 1.0}));
  EXPECT_EQ(map.StopViewOf(1)(1, 1), &AncestryMap::kSeenWithoutHits);
  EXPECT_EQ(map.CheckInvariants(leaves), "");
}

// The free-cell marks (ParticleLookup::StopsNothingInBlock): a block is free only while every
// cell of it holds an entry of the root and no entry with hits; a hit anywhere in it clears
// that, and the root taking a lineage's entries in a merge sets it again.
TEST(AncestryMapTest, ABlockStopsNothingOnlyWhileTheRootSeesEveryCellFreeAndNoEntryHasHits) {
  constexpr int kSide = kFreeBlockSize;
  AncestryMap map(2, 4.0);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  for (int cx = 0; cx < kSide; ++cx) {
    for (int cy = 0; cy < kSide - 1; ++cy) map.Observe(0, cx, cy, 1.0, false);
  }
  EXPECT_FALSE(map.StopViewOf(0).StopsNothingInBlock(0, 0));  // one row of the block unseen
  for (int cx = 0; cx < kSide; ++cx) map.Observe(0, cx, kSide - 1, 1.0, false);
  EXPECT_TRUE(map.StopViewOf(0).StopsNothingInBlock(0, 0));
  EXPECT_TRUE(map.StopViewOf(0).StopsNothingInBlock(kSide - 1, kSide - 1));  // the same block
  EXPECT_FALSE(map.StopViewOf(0).StopsNothingInBlock(kSide, 0));  // the next block: unseen
  EXPECT_FALSE(map.StopViewOf(0).StopsNothingInBlock(-1, 0));     // no tile there

  std::vector<NodeId> leaves = {map.AddChild(root), map.AddChild(root)};
  map.BeginEpoch(leaves);
  map.Observe(1, 5, 5, 1.0, false);  // free observations keep the block free
  map.Observe(0, 2, 3, 1.0, false);
  for (std::size_t p = 0; p < 2; ++p) EXPECT_TRUE(map.StopViewOf(p).StopsNothingInBlock(4, 4));
  EXPECT_EQ(map.CheckInvariants(leaves), "");
  map.Observe(0, 2, 3, 1.0, true);  // particle 0 sees a wall there: no particle may skip it
  for (std::size_t p = 0; p < 2; ++p) EXPECT_FALSE(map.StopViewOf(p).StopsNothingInBlock(4, 4));
  EXPECT_EQ(map.CheckInvariants(leaves), "");

  // Particle 0 dies; particle 1, whose entry of (2, 3) is free, merges into the root: its
  // entries become the root's and the block is free again.
  map.Observe(1, 2, 3, 1.0, false);
  map.DeleteLineage(leaves[0]);
  leaves.erase(leaves.begin());
  map.MergeOnlyChildren(leaves);
  EXPECT_EQ(leaves[0], root);
  map.BeginEpoch(leaves);
  EXPECT_TRUE(map.StopViewOf(0).StopsNothingInBlock(0, 0));
  EXPECT_EQ(map.CheckInvariants(leaves), "");

  // The hit of a lineage that later merges into the root keeps the block from being skipped.
  leaves = {map.AddChild(root), map.AddChild(root)};
  map.BeginEpoch(leaves);
  map.Observe(1, 7, 0, 1.0, true);
  map.DeleteLineage(leaves[0]);
  leaves.erase(leaves.begin());
  map.MergeOnlyChildren(leaves);
  map.BeginEpoch(leaves);
  EXPECT_FALSE(map.StopViewOf(0).StopsNothingInBlock(0, 0));
  EXPECT_EQ(map.CheckInvariants(leaves), "");
}

// A map whose tile columns are dealt to partitions (UsePartitions) against one without: the
// same random trees, traces observed per partition on two threads (each partition's calls in
// the single map's order, as FilterEngine::AddToMapInPartitions does), lineages deleted (all of
// an iteration's at once) and merged by partition in parallel. Every cell's view, the counts and
// the invariants must agree after every iteration.
TEST(AncestryMapTest, APartitionedMapSeesWhatTheSingleOneSees) {
  std::mt19937 prng(7);
  const ParallelExecutor executor(2);
  for (const std::size_t partitions : {std::size_t{2}, std::size_t{4}}) {
    const std::size_t max_particles = 8;
    AncestryMap single(max_particles, 4.0);
    AncestryMap parted(max_particles, 4.0);
    parted.UsePartitions(partitions, &executor);
    ASSERT_EQ(parted.Partitions(), partitions);
    std::vector<NodeId> leaves = {single.CreateRoot()};
    std::vector<NodeId> parted_leaves = {parted.CreateRoot()};
    std::uniform_int_distribution<int> cell(-300, 300);  // tile columns -5 to 4: every partition
    for (int iteration = 0; iteration < 25; ++iteration) {
      struct Trace {
        std::size_t p;
        int cx, cy;
        double chord;
        bool hit;
      };
      std::vector<Trace> traces;
      for (std::size_t p = 0; p < leaves.size(); ++p) {
        for (int k = 0; k < 200; ++k) {
          traces.push_back({p, cell(prng) / 2, cell(prng) / 40,
                            0.25 * static_cast<double>(1 + prng() % 4), prng() % 5 == 0});
        }
      }
      single.BeginEpoch(leaves);
      parted.BeginEpoch(parted_leaves);
      for (const Trace& t : traces) single.Observe(t.p, t.cx, t.cy, t.chord, t.hit);
      // Cells of tiles that do not exist yet are refused and replayed afterwards, in order.
      std::vector<std::vector<Trace>> refused(partitions);
      executor.For(
          partitions,
          [&](std::size_t k) {
            for (const Trace& t : traces) {
              if (parted.PartitionOf(t.cx) == k &&
                  !parted.ObserveInPartition(k, t.p, t.cx, t.cy, t.chord, t.hit)) {
                refused[k].push_back(t);
              }
            }
          },
          1);
      std::size_t replayed = 0;
      for (const std::vector<Trace>& list : refused) {
        for (const Trace& t : list) parted.Observe(t.p, t.cx, t.cy, t.chord, t.hit);
        replayed += list.size();
      }
      if (iteration == 0) {
        EXPECT_EQ(replayed, traces.size());  // no tile at first
      }
      ASSERT_EQ(parted.CheckInvariants(parted_leaves), "") << "iteration " << iteration;
      ASSERT_EQ(parted.EntryCount(), single.EntryCount());
      for (std::size_t p = 0; p < leaves.size(); ++p) {
        for (int cx = -150; cx <= 150; ++cx) {
          for (int cy = -8; cy <= 8; ++cy) {
            const CellStats* a = single.View(p, cx, cy);
            const CellStats* b = parted.View(p, cx, cy);
            ASSERT_EQ(a == nullptr, b == nullptr) << cx << "," << cy;
            if (a != nullptr) {
              ASSERT_EQ(*a, *b) << cx << "," << cy;
            }
          }
        }
      }
      // Resampling: 0..2 children each, at least one survivor, at most max_particles.
      std::vector<std::size_t> kids(leaves.size());
      for (auto& k : kids) k = prng() % 3;
      if (std::accumulate(kids.begin(), kids.end(), std::size_t{0}) == 0) kids[0] = 1;
      while (std::accumulate(kids.begin(), kids.end(), std::size_t{0}) > max_particles) {
        for (auto& k : kids) k = k > 0 ? k - 1 : 0;
        if (std::accumulate(kids.begin(), kids.end(), std::size_t{0}) == 0) kids[0] = 1;
      }
      // The single map deletes one lineage at a time, the partitioned one all of them at once
      // (DeleteLineages, as the engine does).
      std::vector<NodeId> parted_dead;
      for (std::size_t q = 0; q < leaves.size(); ++q) {
        if (kids[q] == 0) {
          single.DeleteLineage(leaves[q]);
          parted_dead.push_back(parted_leaves[q]);
        }
      }
      parted.DeleteLineages(parted_dead);
      single.MergeOnlyChildren(leaves);
      parted.MergeOnlyChildren(parted_leaves);
      std::vector<NodeId> next, parted_next;
      for (std::size_t q = 0; q < leaves.size(); ++q) {
        for (std::size_t c = 0; c < kids[q]; ++c) {
          next.push_back(kids[q] == 1 ? leaves[q] : single.AddChild(leaves[q]));
          parted_next.push_back(kids[q] == 1 ? parted_leaves[q]
                                             : parted.AddChild(parted_leaves[q]));
        }
      }
      leaves = std::move(next);
      parted_leaves = std::move(parted_next);
      ASSERT_EQ(parted.CheckInvariants(parted_leaves), "") << "iteration " << iteration;
      ASSERT_EQ(parted.EntryCount(), single.EntryCount());
      ASSERT_EQ(parted.NodeCount(), single.NodeCount());
    }
    EXPECT_GT(single.EntryCount(), 1000u);
  }
}

// UsePartitions rounds down to a power of two and refuses a map that holds entries.
TEST(AncestryMapTest, UsePartitionsTakesAPowerOfTwoAndOnlyOnAnEmptyMap) {
  const ParallelExecutor executor(2);
  AncestryMap map(2, 4.0);
  map.UsePartitions(3, &executor);
  EXPECT_EQ(map.Partitions(), 2u);
  map.UsePartitions(100, &executor);
  EXPECT_EQ(map.Partitions(), AncestryMap::kMaxPartitions);
  map.UsePartitions(0, &executor);
  EXPECT_EQ(map.Partitions(), 1u);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  map.Observe(0, 1, 1, 1.0, true);
  EXPECT_THROW(map.UsePartitions(2, &executor), std::logic_error);
  // A cell of a tile that does not exist is refused (and left alone), not allocated from a
  // worker thread; one of an existing tile is observed.
  const std::size_t entries = map.EntryCount();
  EXPECT_FALSE(map.ObserveInPartition(0, 0, 5000, 5000, 1.0, true));
  EXPECT_EQ(map.EntryCount(), entries);
  EXPECT_EQ(map.View(0, 5000, 5000), nullptr);
  EXPECT_TRUE(map.ObserveInPartition(0, 0, 2, 1, 1.0, true));
  EXPECT_EQ(*map.View(0, 2, 1), (CellStats{5.0, 1.0}));
}

TEST(AncestryMapTest, GrowthPastTheMemoryBudgetIsRefusedNotAttempted) {
  // 64 MiB: a few hundred tiles near the origin fit; a cell 10^6 cells away would stretch the
  // grid's extent to 10^12 cells (8 bytes each for the map images) and is refused before any
  // allocation, leaving the map as it was.
  AncestryMap map(1, 4.0, std::uint64_t{64} << 20);
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  map.Observe(0, 5, 5, 1.0, true);
  map.Observe(0, 300, -200, 1.0, false);
  EXPECT_THROW(map.Observe(0, 1000000, 1000000, 1.0, true), MemoryBudgetError);
  try {
    map.Observe(0, -1000000, 0, 1.0, true);
  } catch (const MemoryBudgetError& e) {
    EXPECT_NE(std::string(e.what()).find("above the memory budget of 64 MiB"), std::string::npos)
        << e.what();
  }
  ASSERT_NE(map.View(0, 5, 5), nullptr);
  EXPECT_EQ(*map.View(0, 5, 5), (CellStats{5.0, 1.0}));
  EXPECT_EQ(map.CheckInvariants({root}), "");
}

// What a map holds that grows with its particles, each lineage's own entries: `leaves` leaves
// under one root, each observing every cell of columns [0, columns) and rows [0, 64). Stops at
// the first exception, which it rethrows.
// A root that has seen the cells `root_cells` (allocating their tiles) with `count` leaves
// under it, their epoch begun.
std::vector<NodeId> RootWithLeaves(AncestryMap& map, int count,
                                   const std::vector<std::pair<int, int>>& root_cells) {
  const NodeId root = map.CreateRoot();
  map.BeginEpoch({root});
  for (const auto& [cx, cy] : root_cells) map.Observe(0, cx, cy, 1.0, true);
  std::vector<NodeId> leaves;
  for (int i = 0; i < count; ++i) leaves.push_back(map.AddChild(root));
  map.BeginEpoch(leaves);
  return leaves;
}

void ObserveEveryCellForEachLeaf(AncestryMap& map, std::size_t leaves, int columns) {
  for (std::size_t p = 0; p < leaves; ++p) {
    for (int cy = 0; cy < 64; ++cy) {
      for (int cx = 0; cx < columns; ++cx) map.Observe(p, cx, cy, 1.0, (cx + cy) % 7 == 0);
    }
  }
}

TEST(AncestryMapTest, TheBudgetCountsEverythingTheMapReportsHolding) {
  // Entries, the nodes' lists, tiles and rows, after updates, merges and deletions: the account
  // holds at least what Memory() reports (the extent is charged besides, for the images).
  auto account = std::make_shared<MemoryAccount>(std::uint64_t{256} << 20);
  AncestryMap map(16, 4.0, account);
  std::vector<NodeId> leaves = RootWithLeaves(map, 16, {{0, 0}});
  auto covered = [&] {
    const AncestryMap::MemoryUse use = map.Memory();
    const auto held =
        use.entry_blocks + use.nodes + use.tiles + use.cache_rows + use.merge_tables;
    EXPECT_GE(account->charged_bytes(), static_cast<std::int64_t>(held))
        << "entries " << use.entry_blocks << ", nodes " << use.nodes << ", tiles " << use.tiles
        << ", rows " << use.cache_rows << ", merge tables " << use.merge_tables;
  };
  ObserveEveryCellForEachLeaf(map, leaves.size(), 128);
  covered();  // before BeginEpoch: the update charged its entries and lists as it went
  map.BeginEpoch(leaves);
  covered();
  map.DeleteLineages({leaves.begin() + 1, leaves.end()});
  leaves.resize(1);
  map.MergeOnlyChildren(leaves);
  EXPECT_GT(map.Memory().merge_tables, 0u);  // the survivor merged into the root by its table
  map.BeginEpoch(leaves);
  covered();
  EXPECT_EQ(map.CheckInvariants(leaves), "");
}

TEST(AncestryMapTest, EntriesPastTheBudgetAreRefusedAsThePoolGrows) {
  // 4 MiB: the extent of the first tile (81 tiles of 4,096 cells at 8 bytes, 2.5 MiB) and the
  // tile fit, and a few thousand entries; 64 lineages of 4,096 entries each (24 bytes) do not.
  // The refusal comes from the entry pool, before what it holds passes the budget.
  auto account = std::make_shared<MemoryAccount>(std::uint64_t{4} << 20);
  AncestryMap map(64, 4.0, account);
  const std::vector<NodeId> leaves = RootWithLeaves(map, 64, {{0, 0}});
  try {
    ObserveEveryCellForEachLeaf(map, leaves.size(), 64);
    FAIL() << "64 x 4,096 entries fit in 4 MiB";
  } catch (const MemoryBudgetError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(what.find("the map's observation entries") != std::string::npos ||
                what.find("the ancestry tree's entry lists") != std::string::npos)
        << what;
    EXPECT_NE(what.find("above the memory budget of 4.0 MiB"), std::string::npos) << what;
  }
  EXPECT_LE(account->charged_bytes(), std::int64_t{4} << 20);
  const AncestryMap::MemoryUse use = map.Memory();
  EXPECT_LE(use.entry_blocks + use.nodes + use.tiles + use.cache_rows, std::size_t{4} << 20);
}

TEST(AncestryMapTest, EntriesPastTheBudgetAreRefusedInsideThePartitionedUpdate) {
  // The parallel map update (ObserveInPartition on worker threads, FilterEngine's
  // AddToMapInPartitions): the refusal propagates out of the parallel loop.
  ParallelExecutor executor(2);
  auto account = std::make_shared<MemoryAccount>(std::uint64_t{5} << 20);
  AncestryMap map(64, 4.0, account);
  map.UsePartitions(2, &executor);
  ASSERT_EQ(map.Partitions(), 2u);
  // The root allocates the tiles of columns 0-63 (partition 0) and 64-127 (partition 1).
  const std::vector<NodeId> leaves = RootWithLeaves(map, 64, {{0, 0}, {64, 0}});
  EXPECT_THROW(executor.For(
                   2,
                   [&](std::size_t k) {
                     for (std::size_t p = 0; p < leaves.size(); ++p) {
                       for (int cy = 0; cy < 64; ++cy) {
                         for (int cx = 0; cx < 128; ++cx) {
                           if (map.PartitionOf(cx) == k) {
                             ASSERT_TRUE(map.ObserveInPartition(k, p, cx, cy, 1.0, false));
                           }
                         }
                       }
                     }
                   },
                   1),
               MemoryBudgetError);
  EXPECT_LE(account->charged_bytes(), std::int64_t{5} << 20);
}

TEST(AncestryMapTest, MapsSharingAnAccountShareItsBudget) {
  // The hierarchical filter's levels: two maps on one 64 MiB account. Each can stretch its
  // extent to about 43 MiB alone; together the second is refused until the first is destroyed,
  // which credits back what it held.
  auto account = std::make_shared<MemoryAccount>(std::uint64_t{64} << 20);
  constexpr int kFar = 900;  // cells: with the margins (2 kFar + 576)^2 cells at 8 bytes
  auto first = std::make_unique<AncestryMap>(1, 4.0, account);
  const NodeId first_root = first->CreateRoot();
  first->BeginEpoch({first_root});
  first->Observe(0, -kFar, -kFar, 1.0, true);
  first->Observe(0, kFar, kFar, 1.0, true);
  AncestryMap second(1, 4.0, account);
  const NodeId second_root = second.CreateRoot();
  second.BeginEpoch({second_root});
  second.Observe(0, -kFar, -kFar, 1.0, true);
  EXPECT_THROW(second.Observe(0, kFar, kFar, 1.0, true), MemoryBudgetError);
  first.reset();
  second.Observe(0, kFar, kFar, 1.0, true);
  EXPECT_NE(second.View(0, kFar, kFar), nullptr);
  EXPECT_EQ(second.CheckInvariants({second_root}), "");
}

}  // namespace
}  // namespace dpslam
