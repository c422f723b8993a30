#pragma once
// The linear-time DP-SLAM map (paper sections 3.1-3.5; DESIGN.md section 5, "Ancestry tree,
// grid and observation cache"):
//  - one global grid of 64x64-cell tiles that grows as the robot explores; each cell holds a
//    small dynamic array of observation entries {statistics, ancestry node, slot in the node's
//    list}, kept in a BlockPool (no heap allocation per cell; a cell's block shrinks when its
//    list does, so a cell that once held many lineages' entries does not keep their room);
//  - an ancestry tree whose nodes list the entries they wrote and the poses of the iterations
//    they represent; kept minimal by DeleteLineage and MergeOnlyChildren;
//  - the observation cache: for every cell touched in the current epoch a row with, for every
//    current particle, the index of the entry that particle sees (its nearest ancestor's), built
//    lazily on first touch (pass 1: register the cell's entries by node; pass 2: fill the other
//    nodes from their parents in top-down order) and thread-safe, so that proposals can be
//    evaluated in parallel. Rows are recycled at every BeginEpoch.
//
// Reads (View) never change the grid's structure: a cell outside the allocated tiles is
// "unseen". Structure changes (Observe, DeleteLineage, MergeOnlyChildren, AddChild,
// BeginEpoch) are single-threaded, except that with UsePartitions the grid's tile columns are
// dealt to partitions, each with its own block pool and its own part of every node's entry
// list, and ObserveInPartition, DeleteLineage and MergeOnlyChildren work on the partitions in
// parallel (the map update and the tree maintenance; BENCHMARKS.md, "The map update in
// parallel"). A cell's entries are the same, in the same order, whatever the partition count.
// Cell coordinates are integer grid indices.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dpslam/filter/block_pool.hpp"
#include "dpslam/filter/parallel.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/memory_budget.hpp"
#include "dpslam/pose.hpp"

namespace dpslam {

class AncestryMap {
 public:
  using NodeId = std::int32_t;
  static constexpr NodeId kNoNode = -1;
  // View is safe to call from several threads at once (FilterEngine's MapBackend).
  static constexpr bool kConcurrentViews = true;

  // `max_particles` bounds the particles of any epoch (the width of a cache row);
  // `prior_distance_cells` is the distance a lineage's first entry for a cell starts with.
  // Growing the grid's extent, its tiles, the cache rows, the entry pool or the tree's lists past
  // `max_bytes` throws MemoryBudgetError (the extent is charged kBytesPerExtentCell a cell for
  // the map images; the tree's lists at BeginEpoch). A refused extent or tile leaves the map as
  // it was; a refused pool chunk may leave the update or tree change it interrupted half done,
  // and the map may then only be destroyed.
  AncestryMap(std::size_t max_particles, double prior_distance_cells,
              std::uint64_t max_bytes = kDefaultMaxMemoryBytes);
  // ... charging `account`, which other maps share (what this map holds is credited back when
  // it is destroyed).
  AncestryMap(std::size_t max_particles, double prior_distance_cells,
              std::shared_ptr<MemoryAccount> account);
  static constexpr double kBytesPerExtentCell = 8.0;
  // At most this many partitions (a power of two).
  static constexpr std::size_t kMaxPartitions = 4;
  ~AncestryMap();
  AncestryMap(const AncestryMap&) = delete;
  AncestryMap& operator=(const AncestryMap&) = delete;

  // Deals the grid's tile columns to the largest power of two of partitions that is at most
  // `partitions` and kMaxPartitions; with more than one, `executor` (which must outlive the
  // map) runs the partitions' parts of DeleteLineage and MergeOnlyChildren. Only while the map
  // holds no entry (std::logic_error otherwise).
  void UsePartitions(std::size_t partitions, const ParallelExecutor* executor);
  std::size_t Partitions() const { return partitions_; }
  // The partition of the cells of column cx.
  std::size_t PartitionOf(int cx) const {
    return static_cast<std::size_t>(cx >> kTileShift) & (partitions_ - 1);
  }

  // --- Tree -----------------------------------------------------------------------------------
  // Creates the root (the tree must be empty).
  NodeId CreateRoot();
  // Creates a new leaf under `parent`.
  NodeId AddChild(NodeId parent);
  // Appends the pose of one iteration to a node's path.
  void AppendPose(NodeId node, const Pose2& pose);
  // Deletes leaf `leaf` with its entries, then every ancestor left without children.
  void DeleteLineage(NodeId leaf);
  // DeleteLineage of every leaf of `leaves`, in order, with one parallel pass over the
  // partitions for all of them.
  void DeleteLineages(const std::vector<NodeId>& leaves);
  // Merges every only child into its parent (the child's entries replace the parent's in those
  // cells, its path is appended, its children adopted), until no node has exactly one child.
  // Entries of `leaves` that name a merged child are replaced by the node it merged into.
  void MergeOnlyChildren(std::vector<NodeId>& leaves);

  NodeId Parent(NodeId node) const { return nodes_[node].parent; }
  std::size_t ChildCount(NodeId node) const { return nodes_[node].children.size(); }
  bool IsAlive(NodeId node) const {
    return node >= 0 && static_cast<std::size_t>(node) < nodes_.size() && nodes_[node].alive;
  }
  std::size_t NodeCount() const { return live_nodes_; }
  std::size_t EntryCount() const;
  // Entries `node` wrote (its list of observed cells).
  std::size_t EntriesOf(NodeId node) const;
  // The path of the lineage ending at `node`, root first: one pose per iteration.
  std::vector<Pose2> Path(NodeId node) const;

  // --- Observation cache and map access -------------------------------------------------------
  // Starts an epoch for the current particles (particle p is the leaf `leaves[p]`): clears the
  // cache and fixes the top-down node order. Must follow any tree change before View/Observe.
  void BeginEpoch(const std::vector<NodeId>& leaves);
  // What particle p of the current epoch sees in cell (cx, cy): nullptr when no ancestor has
  // observed it. Thread-safe; the pointer stays valid until the next structure change.
  // Inline: this is the hot path of the likelihood (tile lookup, cache tag, row, entry).
  const CellStats* View(std::size_t particle, int cx, int cy) const;
  // View's answers for one particle, cell after cell along a ray: keeps the tile of the last
  // cell (a ray crosses runs of cells of one 64x64 tile), which takes two dependent loads off
  // each cell's lookup. One per thread and trace; valid until the next structure change.
  template <bool kExactStats>
  class ParticleLookup;
  using ParticleView = ParticleLookup<true>;
  ParticleView ViewOf(std::size_t particle) const;
  // The lookup the likelihood uses: like ViewOf, except that a cell the particle sees with no
  // hits reads as kSeenWithoutHits, whose stop probability is the same (0), without loading the
  // entry (the cache row marks such cells). Most cells a beam crosses are seen free, and the
  // entry is the last and least cached load of a lookup (BENCHMARKS.md, "A row marks the cells
  // seen without hits").
  using ParticleStopView = ParticleLookup<false>;
  ParticleStopView StopViewOf(std::size_t particle) const;
  static constexpr CellStats kSeenWithoutHits{1.0, 0.0};
  // Adds one trace (chord in cells, hit or not) to particle p's own entry for the cell, creating
  // it from the visible statistics (or the prior) if the particle's node has none.
  void Observe(std::size_t particle, int cx, int cy, double chord_cells, bool hit);
  // Observe for a cell of partition `partition` (PartitionOf(cx)), if the cell's tile exists;
  // returns false, doing nothing, if it does not (tiles are only allocated by Observe). Calls
  // for different partitions may run concurrently; calls for one partition must come in the
  // order Observe would take them. A tile that is missing stays missing until the next Observe,
  // so every refused call of a cell can be replayed afterwards with Observe, in order, with the
  // same result.
  bool ObserveInPartition(std::size_t partition, std::size_t particle, int cx, int cy,
                          double chord_cells, bool hit);

  // --- Inspection (tests, output) -------------------------------------------------------------
  // The statistics `node`'s lineage sees in a cell, found by walking up the tree (no cache).
  std::optional<CellStats> SlowView(NodeId node, int cx, int cy) const;
  // Calls f(cx, cy, stats) for every cell the lineage of `node` has observed.
  template <class F>
  void ForEachCellOfLineage(NodeId node, F&& f) const;
  // Checks the structural invariants for the current particles `leaves`; returns "" if they
  // hold, else a description of the first violation: every leaf is a current particle, no
  // interior node has one child, every entry's node is alive, each node's entry list matches
  // the cells that hold its entries, at most one entry per (cell, node), counts add up.
  std::string CheckInvariants(const std::vector<NodeId>& leaves) const;
  // Grid bounds in cells, [min, max) over allocated tiles (empty map: all 0).
  void CellBounds(int& min_cx, int& min_cy, int& max_cx, int& max_cy) const;
  // Cache rows built in the current epoch (touched cells with entries).
  std::size_t CacheRows() const { return next_row_.load(std::memory_order_relaxed); }
  // Where the map's memory is, in bytes (benchmarks: what grows with time or with P).
  struct MemoryUse {
    std::size_t entry_blocks = 0;  // the entry pool's chunks, used and free blocks alike
    std::size_t live_entries = 0;  // of which the entries in cells
    std::size_t tiles = 0;         // grid tiles (16 bytes a cell, 8 a block of free marks)
    std::size_t nodes = 0;         // the nodes' entry lists, children and poses (capacity)
    std::size_t cache_rows = 0;    // row chunks held
    std::size_t merge_tables = 0;  // MergeOnlyChildren's tables of cells (scratch, kept)
  };
  MemoryUse Memory() const;
  // Adds `bytes` (negative: frees) to what the map holds; MemoryBudgetError naming `what` past
  // the account's budget, nothing charged. Public for the scratch that lives as long as the map
  // and grows with its particles (FilterEngine's proposals); credited back with the map.
  void Charge(double bytes, const char* what) const;

 private:
  static constexpr int kTileShift = 6;
  static constexpr int kTileSize = 1 << kTileShift;

  struct Entry {
    CellStats stats;
    NodeId node = kNoNode;
    std::int32_t slot = 0;  // index in nodes_[node].refs[the cell's partition]
  };
  // 16 bytes: the cache tag and the cell's block of entries in its partition's pool, whose size
  // class is always BlockClass(size): the smallest that holds the entries. The block index
  // carries the partition in its top bits (kPartitionShift).
  struct Cell {
    // (epoch << 32) | row slot (kSlotShift); the slot is kBuilding while the row is built.
    mutable std::atomic<std::uint64_t> cache_tag{0};
    std::uint32_t block = 0;  // partition and block index (meaningless when size is 0)
    std::uint32_t size = 0;   // entries in the cell
  };
  static_assert(sizeof(Cell) == 16);
  static int BlockClass(std::uint32_t size) { return BlockPool<Entry>::ClassFor(size); }
  // The free-cell marks: a cell's bit is set only while the cell holds an entry of the root and
  // no entry with hits, so that every current particle sees it free (every particle descends
  // from the root). A set bit is cleared by any hit written to the cell; bits are set when the
  // root takes entries in MergeOnlyChildren (or observes a cell itself). A block whose 64 bits are all set stops no trace,
  // which lets the likelihood's ray walk skip it (ParticleLookup::StopsNothingInBlock).
  static_assert(kFreeBlockSize * kFreeBlockSize == 64, "one 64-bit word of marks a block");
  static constexpr int kBlocksPerRow = kTileSize / kFreeBlockSize;
  static constexpr int kBlocksPerTile = kBlocksPerRow * kBlocksPerRow;
  static std::size_t BlockInTile(int cx, int cy) {
    return static_cast<std::size_t>(((cy & (kTileSize - 1)) >> kFreeBlockShift) * kBlocksPerRow +
                                    ((cx & (kTileSize - 1)) >> kFreeBlockShift));
  }
  static std::uint64_t BitInBlock(int cx, int cy) {
    return std::uint64_t{1} << (((cy & (kFreeBlockSize - 1)) << kFreeBlockShift) |
                                (cx & (kFreeBlockSize - 1)));
  }
  std::uint64_t& FreeBlockWord(int cx, int cy) {
    return const_cast<Tile*>(FindTile(cx >> kTileShift, cy >> kTileShift))
        ->free_cells[BlockInTile(cx, cy)];
  }
  void ClearFreeMark(int cx, int cy) { FreeBlockWord(cx, cy) &= ~BitInBlock(cx, cy); }
  // For a cell where the root holds an entry: sets its mark if no entry has hits, else clears
  // it.
  void MarkFreeUnlessHits(const Cell& cell, int cx, int cy);
  // A tile also marks the cells that stop no trace of any current particle (FreeBlockWord).
  struct Tile {
    Cell cells[kTileSize * kTileSize];
    std::uint64_t free_cells[kBlocksPerTile] = {};  // by block: bit (cy & 7) * 8 + (cx & 7)
  };
  struct EntryRef {
    int cx = 0;
    int cy = 0;
    std::int32_t index = 0;  // index in the cell's entries
  };
  // One partition's part of a node's entry list, on its own cache line: partitions append to
  // the same node's lists at the same time.
  struct alignas(64) EntryRefs {
    std::vector<EntryRef> list;
  };
  struct Node {
    NodeId parent = kNoNode;
    std::vector<NodeId> children;
    std::array<EntryRefs, kMaxPartitions> refs;  // by partition
    std::vector<Pose2> poses;
    bool alive = false;
  };
  static constexpr int kPartitionShift = 30;
  static constexpr std::uint32_t kLocalBlockMask = (1u << kPartitionShift) - 1;
  static std::size_t PartitionOfBlock(std::uint32_t block) { return block >> kPartitionShift; }

  static constexpr std::uint32_t kBuilding = 0xFFFFFFFFu;  // row part of a tag being built
  // A row's value for a particle: -1 when no ancestor has an entry in the cell, else the index
  // of the entry it sees, with kNoHitsBit set when that entry has no hits (a cell holds far
  // fewer than 2^30 entries: at most one per live node).
  static constexpr std::int32_t kNoHitsBit = std::int32_t{1} << 30;
  static constexpr std::int32_t RowValue(std::int32_t index, const CellStats& stats) {
    return stats.hits <= 0.0 ? (index | kNoHitsBit) : index;
  }
  static constexpr std::int32_t EntryIndex(std::int32_t row_value) {
    return row_value < 0 ? row_value : (row_value & ~kNoHitsBit);
  }
  // A row's slot: its chunk in the high 16 bits, its place in the chunk in the low 16, so that
  // finding a row (Row, once per cell a beam crosses) takes shifts and no division.
  static constexpr int kSlotShift = 16;
  static constexpr std::uint32_t kSlotMask = (1u << kSlotShift) - 1;

  const Cell* FindCell(int cx, int cy) const;
  // The tile of tile coordinates (tx, ty) (cell coordinates >> kTileShift); nullptr if none.
  const Tile* FindTile(int tx, int ty) const;
  static std::size_t CellInTile(int cx, int cy) {
    return static_cast<std::size_t>((cy & (kTileSize - 1)) * kTileSize + (cx & (kTileSize - 1)));
  }
  Cell& CellAt(int cx, int cy);  // allocates tiles as needed
  // A cell known to exist (it holds an entry, or a tile was allocated for it): no growth check.
  Cell& ExistingCell(int cx, int cy) { return *const_cast<Cell*>(FindCell(cx, cy)); }
  // The cell's entries, [0, cell.size); nullptr when it has none. Valid until the cell changes.
  Entry* Entries(const Cell& cell) {
    return cell.size == 0 ? nullptr
                          : pools_[PartitionOfBlock(cell.block)].Data(
                                BlockClass(cell.size), cell.block & kLocalBlockMask);
  }
  const Entry* Entries(const Cell& cell) const {
    return cell.size == 0 ? nullptr
                          : pools_[PartitionOfBlock(cell.block)].Data(
                                BlockClass(cell.size), cell.block & kLocalBlockMask);
  }
  // A new block of `size_class` in `partition`'s pool, as a cell's block index; a new chunk of
  // the pool is charged to the budget (MemoryBudgetError past it, the block not taken).
  std::uint32_t AllocateBlock(std::size_t partition, int size_class);
  // Doubles the capacity of a node's entry list in `partition` (the map update, before a push
  // to a full list), charging it first.
  void GrowEntryList(std::vector<EntryRef>& refs, std::size_t partition);
  // Charges the nodes' entry lists, children and paths exactly as they are now, in place of
  // what was charged for them so far (BeginEpoch: the map update charges its lists' growth as
  // it goes; merges and frees move and release lists between updates).
  void ChargeTreeLists();
  // The nodes' entry lists, children and paths (capacity), and the node table itself.
  std::size_t NodeBytes() const;
  // Appends an entry to a cell of `partition` (moving the entries to a block twice as large
  // when the block is full); returns its index in the cell.
  std::int32_t PushEntry(Cell& cell, std::size_t partition, const Entry& entry);
  // Removes the cell's last entry (moving the rest to a block half as large when they fit).
  void PopEntry(Cell& cell);
  // Moves the cell's first `count` entries from its block of class `from` to a new block of
  // class `to`.
  void MoveBlock(Cell& cell, int from, int to, std::uint32_t count);
  const std::int32_t* Row(const Cell& cell) const;  // builds lazily
  std::int32_t* BuildRow(const Cell& cell, std::uint64_t tag) const;
  // A finished row (its builder allocated the chunk before publishing the slot).
  std::int32_t* RowAtSlot(std::uint32_t slot) const {
    return chunks_[slot >> kSlotShift].load(std::memory_order_acquire) +
           (slot & kSlotMask) * row_width_;
  }
  // The row numbered `row` of this epoch (allocating its chunk) and its slot.
  std::int32_t* RowPointer(std::uint32_t row, std::uint32_t& slot) const;
  void RemoveEntry(Cell& cell, std::int32_t index);
  void ReleaseUnusedRowChunks();
  void DropEntries(NodeId node, std::size_t partition);
  // MergeOnlyChildren's entry part for one (parent, only child) pair in one partition.
  void MergeEntries(NodeId parent, NodeId child, std::size_t partition);
  // Observe's body for an existing cell of `partition`.
  void ObserveCell(Cell& cell, std::size_t partition, std::size_t particle, int cx, int cy,
                   double chord_cells, bool hit);
  // Runs body(k) for every partition k, in parallel when there are several.
  void ForEachPartition(const std::function<void(std::size_t)>& body);
  void FreeNode(NodeId node);
  NodeId NewNode(NodeId parent);

  std::size_t max_particles_;
  double prior_distance_cells_;
  std::shared_ptr<MemoryAccount> account_;
  mutable std::atomic<std::int64_t> charged_bytes_{0};  // this map's share of account_
  std::size_t partitions_ = 1;
  const ParallelExecutor* executor_ = nullptr;
  std::array<BlockPool<Entry>, kMaxPartitions> pools_;  // by partition
  // What is charged for each pool (its ReservedBytes when last charged), each on its own cache
  // line: partitions grow their pools at the same time.
  struct alignas(64) ChargedBytes {
    std::size_t bytes = 0;
  };
  std::array<ChargedBytes, kMaxPartitions> entry_bytes_charged_;
  std::array<ChargedBytes, kMaxPartitions> list_bytes_charged_;  // GrowEntryList's since then
  std::array<ChargedBytes, kMaxPartitions> table_bytes_charged_;  // MergeEntries' cell tables
  std::size_t tree_bytes_charged_ = 0;  // ChargeTreeLists' last count

  // Grid: tiles_ covers tile columns [tile_x0_, tile_x0_ + tiles_w_) and rows likewise.
  std::vector<std::unique_ptr<Tile>> tiles_;
  int tile_x0_ = 0, tile_y0_ = 0, tiles_w_ = 0, tiles_h_ = 0;

  std::vector<Node> nodes_;
  NodeId root_ = kNoNode;  // CreateRoot's node: an ancestor of every particle while it lives
  std::vector<NodeId> free_nodes_;
  std::size_t live_nodes_ = 0;
  // Entries in cells, by partition (each on its own cache line).
  struct alignas(64) EntryCounter {
    std::size_t entries = 0;
  };
  std::array<EntryCounter, kMaxPartitions> live_entries_;

  // Epoch state.
  std::uint32_t epoch_ = 0;
  std::vector<NodeId> leaves_;
  std::vector<NodeId> top_down_;  // live nodes, parents before children
  // Row pool: fixed table of chunk pointers so that readers never see a reallocation. A row is
  // as wide as the epoch's particle count (row_width_); a chunk holds chunk_ints_ int32s, i.e.
  // rows_per_chunk_ rows of the epoch. Chunks above what recent epochs used are freed at
  // BeginEpoch.
  static constexpr std::size_t kChunkInts = std::size_t{1} << 16;
  static constexpr std::size_t kMaxChunks = 1 << 15;
  std::size_t chunk_ints_;
  std::size_t row_width_ = 1;
  std::size_t rows_per_chunk_ = 1;  // at most 1 << kSlotShift
  std::size_t chunks_in_use_high_ = 0;  // decaying maximum of the chunks recent epochs used
  mutable std::unique_ptr<std::atomic<std::int32_t*>[]> chunks_;
  mutable std::vector<std::unique_ptr<std::int32_t[]>> chunk_storage_;  // by chunk index
  mutable std::mutex chunk_mutex_;
  mutable std::atomic<std::uint32_t> next_row_{0};
  struct Scratch;
  std::unique_ptr<Scratch> scratch_;
};

inline const AncestryMap::Tile* AncestryMap::FindTile(int tx, int ty) const {
  tx -= tile_x0_;
  ty -= tile_y0_;
  if (tx < 0 || ty < 0 || tx >= tiles_w_ || ty >= tiles_h_) return nullptr;
  return tiles_[static_cast<std::size_t>(ty) * tiles_w_ + tx].get();
}

inline const AncestryMap::Cell* AncestryMap::FindCell(int cx, int cy) const {
  const Tile* tile = FindTile(cx >> kTileShift, cy >> kTileShift);
  return tile == nullptr ? nullptr : &tile->cells[CellInTile(cx, cy)];
}

inline const std::int32_t* AncestryMap::Row(const Cell& cell) const {
  const std::uint64_t tag = cell.cache_tag.load(std::memory_order_acquire);
  if ((tag >> 32) == epoch_) {
    const auto slot = static_cast<std::uint32_t>(tag & 0xFFFFFFFFu);
    if (slot != kBuilding) return RowAtSlot(slot);
  }
  return BuildRow(cell, tag);
}

template <bool kExactStats>
class AncestryMap::ParticleLookup {
 public:
  ParticleLookup(const AncestryMap& map, std::size_t particle) : map_(map), particle_(particle) {}
  // Always inlined: the likelihood's walk calls it once per cell, and with two walks
  // instantiated (penetration_model.hpp, the scan level's and the levels' above) GCC no longer
  // inlines it by itself (callgrind: 8 % more instructions on loop5).
  [[gnu::always_inline]] const CellStats* operator()(int cx, int cy) const {
    const Tile* tile = TileOf(cx, cy);
    if (tile == nullptr) return nullptr;
    const Cell& cell = tile->cells[CellInTile(cx, cy)];
    if (cell.size == 0) return nullptr;
    const std::int32_t value = map_.Row(cell)[particle_];
    if (value < 0) return nullptr;
    if (!kExactStats && (value & kNoHitsBit) != 0) return &kSeenWithoutHits;
    return &map_.Entries(cell)[value & ~kNoHitsBit].stats;
  }
  // True when no cell of the block (kFreeBlockSize square) of cell (cx, cy) stops a trace of any
  // current particle (KnowsFreeBlocks: the likelihood's walk skips the block).
  [[gnu::always_inline]] bool StopsNothingInBlock(int cx, int cy) const {
    const Tile* tile = TileOf(cx, cy);
    return tile != nullptr && tile->free_cells[BlockInTile(cx, cy)] == ~std::uint64_t{0};
  }

 private:
  // The tile of cell (cx, cy), nullptr if none; kept for the next call.
  const Tile* TileOf(int cx, int cy) const {
    const int tx = cx >> kTileShift;
    const int ty = cy >> kTileShift;
    if (tx != tile_x_ || ty != tile_y_) {
      tile_ = map_.FindTile(tx, ty);
      tile_x_ = tx;
      tile_y_ = ty;
    }
    return tile_;
  }
  const AncestryMap& map_;
  std::size_t particle_;
  // No tile yet: INT_MIN is no cell's tile coordinate (cx >> kTileShift > INT_MIN).
  mutable const Tile* tile_ = nullptr;
  mutable int tile_x_ = std::numeric_limits<int>::min();
  mutable int tile_y_ = std::numeric_limits<int>::min();
};

inline AncestryMap::ParticleView AncestryMap::ViewOf(std::size_t particle) const {
  return ParticleView(*this, particle);
}

inline AncestryMap::ParticleStopView AncestryMap::StopViewOf(std::size_t particle) const {
  return ParticleStopView(*this, particle);
}

inline const CellStats* AncestryMap::View(std::size_t particle, int cx, int cy) const {
  return ViewOf(particle)(cx, cy);
}

template <class F>
void AncestryMap::ForEachCellOfLineage(NodeId node, F&& f) const {
  // Depth of each ancestor: the deepest ancestor's entry wins in a cell.
  std::vector<std::int32_t> depth_of(nodes_.size(), -1);
  std::vector<NodeId> chain;
  for (NodeId n = node; n != kNoNode; n = nodes_[n].parent) chain.push_back(n);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    depth_of[chain[i]] = static_cast<std::int32_t>(chain.size() - i);
  }
  for (NodeId n : chain) {
    for (std::size_t k = 0; k < partitions_; ++k) {
      for (const EntryRef& ref : nodes_[n].refs[k].list) {
        const Cell* cell = FindCell(ref.cx, ref.cy);
        // Report the cell once: from the deepest ancestor having an entry there.
        const Entry* best = nullptr;
        std::int32_t best_depth = -1;
        const Entry* entries = Entries(*cell);
        for (std::uint32_t j = 0; j < cell->size; ++j) {
          const Entry& e = entries[j];
          if (depth_of[e.node] > best_depth) {
            best_depth = depth_of[e.node];
            best = &e;
          }
        }
        if (best != nullptr && best->node == n) f(ref.cx, ref.cy, best->stats);
      }
    }
  }
}

}  // namespace dpslam
