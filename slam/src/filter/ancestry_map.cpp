#include "dpslam/filter/ancestry_map.hpp"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

namespace dpslam {
namespace {

constexpr std::int32_t kUnset = -2;

}  // namespace

// Where one node's entries are, by cell: an open-addressing table from a cell to the index of
// the node's entry in that cell (MergeEntries' search for the parent's entry). Filled afresh for
// each use; a slot is taken when its stamp equals the current fill's.
class CellIndexTable {
 public:
  // The bytes the table holds once sized for `count` insertions (it never shrinks).
  std::size_t BytesFor(std::size_t count) const {
    return std::max(keys_.size(), CapacityFor(count)) * kBytesPerSlot;
  }
  std::size_t Bytes() const { return keys_.size() * kBytesPerSlot; }
  // Empties the table and sizes it for `count` insertions.
  void Reset(std::size_t count) {
    const std::size_t capacity = CapacityFor(count);
    if (capacity > keys_.size()) {
      keys_.assign(capacity, 0);
      indices_.assign(capacity, 0);
      stamps_.assign(capacity, 0);
      stamp_ = 0;
    }
    if (++stamp_ == 0) {  // the stamps wrapped: no slot may look taken
      std::fill(stamps_.begin(), stamps_.end(), 0);
      stamp_ = 1;
    }
    mask_ = keys_.size() - 1;
  }
  // Records `index` for cell (cx, cy), which must not be in the table yet.
  void Insert(int cx, int cy, std::int32_t index) {
    const std::uint64_t key = Key(cx, cy);
    std::size_t slot = Hash(key);
    while (stamps_[slot] == stamp_) slot = (slot + 1) & mask_;
    keys_[slot] = key;
    indices_[slot] = index;
    stamps_[slot] = stamp_;
  }
  // The index recorded for cell (cx, cy), or -1.
  std::int32_t Find(int cx, int cy) const {
    const std::uint64_t key = Key(cx, cy);
    for (std::size_t slot = Hash(key); stamps_[slot] == stamp_; slot = (slot + 1) & mask_) {
      if (keys_[slot] == key) return indices_[slot];
    }
    return -1;
  }

 private:
  static constexpr std::size_t kBytesPerSlot =
      sizeof(std::uint64_t) + sizeof(std::int32_t) + sizeof(std::uint32_t);
  static std::size_t CapacityFor(std::size_t count) {
    std::size_t capacity = 16;
    while (capacity < 2 * count) capacity *= 2;
    return capacity;
  }
  static std::uint64_t Key(int cx, int cy) {
    return (std::uint64_t{static_cast<std::uint32_t>(cx)} << 32) | static_cast<std::uint32_t>(cy);
  }
  std::size_t Hash(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & mask_;
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> indices_;
  std::vector<std::uint32_t> stamps_;
  std::uint32_t stamp_ = 0;
  std::size_t mask_ = 0;
};

// Per-thread scratch for building cache rows (one value per ancestry node), and per partition
// the table of a merge's parent entries.
struct AncestryMap::Scratch {
  tbb::enumerable_thread_specific<std::vector<std::int32_t>> per_thread;
  std::array<CellIndexTable, kMaxPartitions> parent_entries;
};

AncestryMap::AncestryMap(std::size_t max_particles, double prior_distance_cells,
                         std::uint64_t max_bytes)
    : AncestryMap(max_particles, prior_distance_cells, std::make_shared<MemoryAccount>(max_bytes)) {
}

AncestryMap::AncestryMap(std::size_t max_particles, double prior_distance_cells,
                         std::shared_ptr<MemoryAccount> account)
    : max_particles_(std::max<std::size_t>(1, max_particles)),
      prior_distance_cells_(prior_distance_cells),
      account_(std::move(account)),
      chunk_ints_(std::max(kChunkInts, max_particles_)),
      chunks_(new std::atomic<std::int32_t*>[kMaxChunks]),
      scratch_(std::make_unique<Scratch>()) {
  for (std::size_t i = 0; i < kMaxChunks; ++i) chunks_[i].store(nullptr);
}

AncestryMap::~AncestryMap() {
  account_->Charge(-static_cast<double>(charged_bytes_.load(std::memory_order_relaxed)), "");
}

void AncestryMap::Charge(double bytes, const char* what) const {
  account_->Charge(bytes, what);
  charged_bytes_.fetch_add(static_cast<std::int64_t>(bytes), std::memory_order_relaxed);
}

void AncestryMap::UsePartitions(std::size_t partitions, const ParallelExecutor* executor) {
  if (EntryCount() != 0) {
    throw std::logic_error("AncestryMap::UsePartitions: the map already holds entries");
  }
  partitions_ = 1;
  while (partitions_ * 2 <= std::min(partitions, kMaxPartitions)) partitions_ *= 2;
  executor_ = partitions_ > 1 ? executor : nullptr;
}

void AncestryMap::ForEachPartition(const std::function<void(std::size_t)>& body) {
  if (executor_ == nullptr) {
    for (std::size_t k = 0; k < partitions_; ++k) body(k);
  } else {
    executor_->For(partitions_, body, 1);
  }
}

std::size_t AncestryMap::EntryCount() const {
  std::size_t total = 0;
  for (const EntryCounter& counter : live_entries_) total += counter.entries;
  return total;
}

std::size_t AncestryMap::EntriesOf(NodeId node) const {
  std::size_t total = 0;
  for (const EntryRefs& refs : nodes_[node].refs) total += refs.list.size();
  return total;
}

// --- Grid ----------------------------------------------------------------------------------

AncestryMap::Cell& AncestryMap::CellAt(int cx, int cy) {
  const int gx = cx >> kTileShift;
  const int gy = cy >> kTileShift;
  if (tiles_w_ == 0 || gx < tile_x0_ || gy < tile_y0_ || gx >= tile_x0_ + tiles_w_ ||
      gy >= tile_y0_ + tiles_h_) {
    // Grow the tile table with a margin of 4 tiles; tiles themselves never move.
    constexpr int kMargin = 4;
    int x0 = tiles_w_ == 0 ? gx - kMargin : std::min(tile_x0_, gx - kMargin);
    int y0 = tiles_h_ == 0 ? gy - kMargin : std::min(tile_y0_, gy - kMargin);
    int x1 = tiles_w_ == 0 ? gx + kMargin + 1 : std::max(tile_x0_ + tiles_w_, gx + kMargin + 1);
    int y1 = tiles_h_ == 0 ? gy + kMargin + 1 : std::max(tile_y0_ + tiles_h_, gy + kMargin + 1);
    Charge((static_cast<double>(x1 - x0) * (y1 - y0) - static_cast<double>(tiles_w_) * tiles_h_) *
               (kTileSize * kTileSize) * kBytesPerExtentCell,
           "the map's extent (with its images)");
    std::vector<std::unique_ptr<Tile>> grown(static_cast<std::size_t>(x1 - x0) * (y1 - y0));
    for (int ty = 0; ty < tiles_h_; ++ty) {
      for (int tx = 0; tx < tiles_w_; ++tx) {
        grown[static_cast<std::size_t>(ty + tile_y0_ - y0) * (x1 - x0) + (tx + tile_x0_ - x0)] =
            std::move(tiles_[static_cast<std::size_t>(ty) * tiles_w_ + tx]);
      }
    }
    tiles_ = std::move(grown);
    tile_x0_ = x0;
    tile_y0_ = y0;
    tiles_w_ = x1 - x0;
    tiles_h_ = y1 - y0;
  }
  auto& tile = tiles_[static_cast<std::size_t>(gy - tile_y0_) * tiles_w_ + (gx - tile_x0_)];
  if (!tile) {
    Charge(sizeof(Tile), "the map's grid");
    tile = std::make_unique<Tile>();
  }
  return tile->cells[(cy & (kTileSize - 1)) * kTileSize + (cx & (kTileSize - 1))];
}

void AncestryMap::CellBounds(int& min_cx, int& min_cy, int& max_cx, int& max_cy) const {
  min_cx = tile_x0_ * kTileSize;
  min_cy = tile_y0_ * kTileSize;
  max_cx = (tile_x0_ + tiles_w_) * kTileSize;
  max_cy = (tile_y0_ + tiles_h_) * kTileSize;
}

std::uint32_t AncestryMap::AllocateBlock(std::size_t partition, int size_class) {
  BlockPool<Entry>& pool = pools_[partition];
  const std::uint32_t local = pool.Allocate(size_class);
  if (local > kLocalBlockMask) {
    pool.Free(size_class, local);
    throw std::length_error("AncestryMap: more than 2^30 entries of one size in a partition");
  }
  // A new chunk is charged as soon as it is taken (the pool only grows): this is where the map's
  // memory grows with the particles. Partitions charge concurrently; the account is atomic.
  std::size_t& charged = entry_bytes_charged_[partition].bytes;
  if (pool.ReservedBytes() != charged) {
    try {
      Charge(static_cast<double>(pool.ReservedBytes() - charged), "the map's observation entries");
    } catch (...) {
      pool.Free(size_class, local);
      throw;
    }
    charged = pool.ReservedBytes();
  }
  return static_cast<std::uint32_t>(partition << kPartitionShift) | local;
}

void AncestryMap::GrowEntryList(std::vector<EntryRef>& refs, std::size_t partition) {
  const std::size_t capacity = std::max<std::size_t>(4, 2 * refs.capacity());
  const std::size_t bytes = (capacity - refs.capacity()) * sizeof(EntryRef);
  Charge(static_cast<double>(bytes), "the ancestry tree's entry lists");
  list_bytes_charged_[partition].bytes += bytes;
  refs.reserve(capacity);
}

std::size_t AncestryMap::NodeBytes() const {
  std::size_t bytes = nodes_.capacity() * sizeof(Node);
  for (const Node& node : nodes_) {
    for (const EntryRefs& refs : node.refs) bytes += refs.list.capacity() * sizeof(EntryRef);
    bytes += node.children.capacity() * sizeof(NodeId) + node.poses.capacity() * sizeof(Pose2);
  }
  return bytes;
}

void AncestryMap::ChargeTreeLists() {
  const std::size_t bytes = NodeBytes();
  double charged = static_cast<double>(tree_bytes_charged_);
  for (ChargedBytes& grown : list_bytes_charged_) {
    charged += static_cast<double>(grown.bytes);
    grown.bytes = 0;
  }
  tree_bytes_charged_ = 0;  // what is charged is `charged`, until the line below succeeds
  Charge(static_cast<double>(bytes) - charged, "the ancestry tree's entry lists");
  tree_bytes_charged_ = bytes;
}

void AncestryMap::MoveBlock(Cell& cell, int from, int to, std::uint32_t count) {
  const std::size_t partition = PartitionOfBlock(cell.block);
  BlockPool<Entry>& pool = pools_[partition];
  const std::uint32_t block = AllocateBlock(partition, to);
  const Entry* old = pool.Data(from, cell.block & kLocalBlockMask);
  std::copy(old, old + count, pool.Data(to, block & kLocalBlockMask));
  pool.Free(from, cell.block & kLocalBlockMask);
  cell.block = block;
}

std::int32_t AncestryMap::PushEntry(Cell& cell, std::size_t partition, const Entry& entry) {
  const std::uint32_t size = cell.size;
  if (size == 0) {
    cell.block = AllocateBlock(partition, 0);
  } else if (BlockClass(size + 1) != BlockClass(size)) {
    MoveBlock(cell, BlockClass(size), BlockClass(size + 1), size);
  }
  cell.size = size + 1;
  Entries(cell)[size] = entry;
  return static_cast<std::int32_t>(size);
}

void AncestryMap::PopEntry(Cell& cell) {
  const std::uint32_t size = cell.size - 1;
  if (size == 0) {
    pools_[PartitionOfBlock(cell.block)].Free(0, cell.block & kLocalBlockMask);
  } else if (BlockClass(size) != BlockClass(size + 1)) {
    MoveBlock(cell, BlockClass(size + 1), BlockClass(size), size);
  }
  cell.size = size;
}

// --- Tree ----------------------------------------------------------------------------------

AncestryMap::NodeId AncestryMap::NewNode(NodeId parent) {
  NodeId id;
  if (!free_nodes_.empty()) {
    id = free_nodes_.back();
    free_nodes_.pop_back();
  } else {
    id = static_cast<NodeId>(nodes_.size());
    nodes_.emplace_back();
  }
  Node& node = nodes_[id];
  node.parent = parent;
  node.children.clear();
  for (EntryRefs& refs : node.refs) refs.list.clear();
  node.poses.clear();
  node.alive = true;
  ++live_nodes_;
  if (parent != kNoNode) nodes_[parent].children.push_back(id);
  return id;
}

void AncestryMap::FreeNode(NodeId id) {
  Node& node = nodes_[id];
  node.alive = false;
  node.parent = kNoNode;
  node.children.clear();
  for (EntryRefs& refs : node.refs) {
    refs.list.clear();
    refs.list.shrink_to_fit();
  }
  node.poses.clear();
  node.poses.shrink_to_fit();
  free_nodes_.push_back(id);
  --live_nodes_;
}

AncestryMap::NodeId AncestryMap::CreateRoot() {
  if (live_nodes_ != 0) throw std::logic_error("AncestryMap::CreateRoot: tree is not empty");
  root_ = NewNode(kNoNode);
  return root_;
}

AncestryMap::NodeId AncestryMap::AddChild(NodeId parent) {
  if (!IsAlive(parent)) throw std::logic_error("AncestryMap::AddChild: dead parent");
  return NewNode(parent);
}

void AncestryMap::AppendPose(NodeId node, const Pose2& pose) { nodes_[node].poses.push_back(pose); }

std::vector<Pose2> AncestryMap::Path(NodeId node) const {
  std::vector<NodeId> chain;
  for (NodeId n = node; n != kNoNode; n = nodes_[n].parent) chain.push_back(n);
  std::vector<Pose2> path;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const auto& poses = nodes_[*it].poses;
    path.insert(path.end(), poses.begin(), poses.end());
  }
  return path;
}

// Removes entry `index` of `cell` and its reference in the owner node's list (both by moving
// the last element into the hole and fixing the moved element's back-pointer): O(1).
void AncestryMap::RemoveEntry(Cell& cell, std::int32_t index) {
  const std::size_t k = PartitionOfBlock(cell.block);
  Entry* entries = Entries(cell);
  const Entry removed = entries[index];
  std::vector<EntryRef>& owner_refs = nodes_[removed.node].refs[k].list;
  const auto last_ref = static_cast<std::int32_t>(owner_refs.size()) - 1;
  if (removed.slot != last_ref) {
    const EntryRef moved = owner_refs[last_ref];
    owner_refs[removed.slot] = moved;
    Cell& moved_cell = ExistingCell(moved.cx, moved.cy);
    Entries(moved_cell)[moved.index].slot = removed.slot;  // may be `cell` itself: no pointer kept
  }
  owner_refs.pop_back();
  const auto last = static_cast<std::int32_t>(cell.size) - 1;
  entries = Entries(cell);
  if (index != last) {
    entries[index] = entries[last];
    const Entry& moved = entries[index];
    nodes_[moved.node].refs[k].list[moved.slot].index = index;
  }
  PopEntry(cell);
  --live_entries_[k].entries;
}

// Removes every entry of node `id` in partition `k` from its cell (moving the cell's last
// entry into the hole and fixing that entry's back-pointer) and empties the node's list there;
// the node's own list needs no swaps since all of it goes: one cell access per entry.
void AncestryMap::DropEntries(NodeId id, std::size_t k) {
  const bool root = id == root_;  // its cells lose the entry every particle saw
  std::vector<EntryRef>& refs = nodes_[id].refs[k].list;
  for (const EntryRef& ref : refs) {
    Cell& cell = ExistingCell(ref.cx, ref.cy);
    if (root) ClearFreeMark(ref.cx, ref.cy);
    Entry* entries = Entries(cell);
    const auto last = static_cast<std::int32_t>(cell.size) - 1;
    if (ref.index != last) {
      entries[ref.index] = entries[last];
      const Entry& moved = entries[ref.index];  // another node's (one entry per node)
      nodes_[moved.node].refs[k].list[moved.slot].index = ref.index;
    }
    PopEntry(cell);
  }
  live_entries_[k].entries -= refs.size();
  refs.clear();
}

void AncestryMap::DeleteLineage(NodeId leaf) { DeleteLineages({leaf}); }

// Paper section 3.5, first case: a node without surviving descendants is removed with its
// entries, and so is every ancestor that this leaves childless. The tree is cut first, leaf by
// leaf, which fixes the nodes that go and their order; then every partition drops those nodes'
// entries in that order (the same entries in the same order as one lineage at a time), all
// partitions in one parallel pass.
void AncestryMap::DeleteLineages(const std::vector<NodeId>& leaves) {
  std::vector<NodeId> going;
  for (NodeId leaf : leaves) {
    NodeId n = leaf;
    while (n != kNoNode && IsAlive(n) && nodes_[n].children.empty()) {
      going.push_back(n);
      nodes_[n].alive = false;  // its entries and lists stay until FreeNode below
      const NodeId parent = nodes_[n].parent;
      if (parent != kNoNode) {
        auto& siblings = nodes_[parent].children;
        siblings.erase(std::find(siblings.begin(), siblings.end(), n));
      }
      n = parent;
    }
  }
  if (going.empty()) return;
  ForEachPartition([this, &going](std::size_t k) {
    for (NodeId id : going) DropEntries(id, k);
  });
  for (NodeId id : going) FreeNode(id);
}

// Paper section 3.5, second case: for each entry of the only child, the parent's entry in that
// cell (if any) takes the child's statistics and the child's entry is removed; otherwise the
// child's entry becomes the parent's. O(entries of the child x entries per cell). The tree is
// merged first, which fixes the (parent, child) pairs and their order; then every partition
// merges the pairs' entries in that order, all partitions in one parallel pass.
void AncestryMap::MergeOnlyChildren(std::vector<NodeId>& leaves) {
  std::vector<NodeId> merged_into(nodes_.size(), kNoNode);
  std::vector<std::pair<NodeId, NodeId>> merges;  // (parent, child), in merge order
  for (std::size_t id = 0; id < nodes_.size(); ++id) {
    const auto parent_id = static_cast<NodeId>(id);
    while (nodes_[parent_id].alive && nodes_[parent_id].children.size() == 1) {
      const NodeId child_id = nodes_[parent_id].children.front();
      merges.emplace_back(parent_id, child_id);
      Node& child = nodes_[child_id];
      Node& parent = nodes_[parent_id];
      parent.poses.insert(parent.poses.end(), child.poses.begin(), child.poses.end());
      parent.children = child.children;
      for (NodeId grandchild : parent.children) nodes_[grandchild].parent = parent_id;
      child.children.clear();
      child.alive = false;  // its entries and lists stay until FreeNode below
      merged_into[child_id] = parent_id;
    }
  }
  if (!merges.empty()) {
    ForEachPartition([this, &merges](std::size_t k) {
      for (const auto& [parent, child] : merges) MergeEntries(parent, child, k);
    });
  }
  for (const auto& merge : merges) FreeNode(merge.second);
  for (NodeId& leaf : leaves) {
    while (leaf != kNoNode && merged_into[leaf] != kNoNode) leaf = merged_into[leaf];
  }
}

// Finding the parent's entry in each of the child's cells: by a scan of the cell's entries
// (as many as live nodes that have seen the cell, so it grows with P), or, when the parent has
// at most kTableRatio entries per entry of the child, by a table of the parent's entries built
// first. Each child entry is in its own cell, so the table's indices stay right while the
// merge changes cells it has already passed.
void AncestryMap::MergeEntries(NodeId parent_id, NodeId child_id, std::size_t k) {
  constexpr std::size_t kTableRatio = 16;
  const bool into_root = parent_id == root_;
  std::vector<EntryRef>& child_refs = nodes_[child_id].refs[k].list;
  std::vector<EntryRef>& parent_refs = nodes_[parent_id].refs[k].list;
  CellIndexTable& table = scratch_->parent_entries[k];
  const bool use_table = parent_refs.size() <= kTableRatio * child_refs.size();
  if (use_table) {
    std::size_t& charged = table_bytes_charged_[k].bytes;
    if (table.BytesFor(parent_refs.size()) > charged) {
      const std::size_t bytes = table.BytesFor(parent_refs.size());
      Charge(static_cast<double>(bytes - charged), "the merge's table of cells");
      charged = bytes;
    }
    table.Reset(parent_refs.size());
    for (const EntryRef& ref : parent_refs) table.Insert(ref.cx, ref.cy, ref.index);
  }
  while (!child_refs.empty()) {
    const EntryRef ref = child_refs.back();
    Cell& cell = ExistingCell(ref.cx, ref.cy);
    Entry* entries = Entries(cell);
    std::int32_t parent_entry = -1;
    if (use_table) {
      parent_entry = table.Find(ref.cx, ref.cy);
    } else {
      for (std::uint32_t j = 0; j < cell.size; ++j) {
        if (entries[j].node == parent_id) {
          parent_entry = static_cast<std::int32_t>(j);
          break;
        }
      }
    }
    if (parent_entry >= 0) {
      entries[parent_entry].stats = entries[ref.index].stats;
      RemoveEntry(cell, ref.index);
    } else {
      Entry& entry = entries[ref.index];
      entry.node = parent_id;
      entry.slot = static_cast<std::int32_t>(parent_refs.size());
      parent_refs.push_back(ref);
      child_refs.pop_back();
    }
    // The root now holds an entry here. (Other merges move or copy existing statistics, so a
    // cell whose entries had no hits still has none.)
    if (into_root) MarkFreeUnlessHits(cell, ref.cx, ref.cy);
  }
}

// --- Observation cache ---------------------------------------------------------------------

void AncestryMap::BeginEpoch(const std::vector<NodeId>& leaves) {
  if (leaves.size() > max_particles_) {
    throw std::logic_error("AncestryMap::BeginEpoch: more particles than max_particles");
  }
  ReleaseUnusedRowChunks();
  ChargeTreeLists();
  ++epoch_;
  leaves_ = leaves;
  row_width_ = std::max<std::size_t>(1, leaves_.size());
  rows_per_chunk_ = std::min(chunk_ints_ / row_width_, std::size_t{1} << kSlotShift);
  next_row_.store(0, std::memory_order_relaxed);
  top_down_.clear();
  for (std::size_t id = 0; id < nodes_.size(); ++id) {
    if (nodes_[id].alive && nodes_[id].parent == kNoNode)
      top_down_.push_back(static_cast<NodeId>(id));
  }
  for (std::size_t i = 0; i < top_down_.size(); ++i) {
    for (NodeId child : nodes_[top_down_[i]].children) top_down_.push_back(child);
  }
}

// Frees the row chunks beyond twice what the recent epochs used (the high mark halves its
// distance to the last epoch's use at every epoch, so a peak is forgotten in a few epochs).
// Single-threaded (BeginEpoch).
void AncestryMap::ReleaseUnusedRowChunks() {
  const std::size_t rows = next_row_.load(std::memory_order_relaxed);
  const std::size_t used = (rows + rows_per_chunk_ - 1) / rows_per_chunk_;
  chunks_in_use_high_ = std::max(used, (chunks_in_use_high_ + used + 1) / 2);
  const std::size_t keep = 2 * chunks_in_use_high_ + 1;
  for (std::size_t chunk = keep; chunk < chunk_storage_.size(); ++chunk) {
    chunks_[chunk].store(nullptr, std::memory_order_relaxed);
    if (chunk_storage_[chunk]) Charge(-static_cast<double>(chunk_ints_ * sizeof(std::int32_t)), "");
    chunk_storage_[chunk].reset();
  }
  if (chunk_storage_.size() > keep) chunk_storage_.resize(keep);
}

std::int32_t* AncestryMap::RowPointer(std::uint32_t row, std::uint32_t& slot) const {
  static_assert(kMaxChunks <= (std::size_t{1} << (32 - kSlotShift)) - 1,
                "a slot's chunk never reaches kBuilding's");
  const std::size_t chunk = row / rows_per_chunk_;
  if (chunk >= kMaxChunks) throw std::length_error("AncestryMap: observation cache is full");
  const std::size_t in_chunk = row % rows_per_chunk_;
  slot = static_cast<std::uint32_t>((chunk << kSlotShift) | in_chunk);
  std::int32_t* base = chunks_[chunk].load(std::memory_order_acquire);
  if (base == nullptr) {
    std::lock_guard<std::mutex> lock(chunk_mutex_);
    base = chunks_[chunk].load(std::memory_order_acquire);
    if (base == nullptr) {
      if (chunk_storage_.size() <= chunk) chunk_storage_.resize(chunk + 1);
      Charge(static_cast<double>(chunk_ints_ * sizeof(std::int32_t)), "the observation cache");
      chunk_storage_[chunk] = std::make_unique_for_overwrite<std::int32_t[]>(chunk_ints_);
      base = chunk_storage_[chunk].get();
      chunks_[chunk].store(base, std::memory_order_release);
    }
  }
  return base + in_chunk * row_width_;
}

// Paper section 3.3, "Building the observation cache": pass 1 registers the cell's entries by
// node, pass 2 fills the other nodes from their parents, top-down; the row keeps the leaves.
std::int32_t* AncestryMap::BuildRow(const Cell& cell, std::uint64_t tag) const {
  const std::uint64_t epoch_bits = static_cast<std::uint64_t>(epoch_) << 32;
  while (true) {
    if ((tag >> 32) == epoch_) {
      const auto slot = static_cast<std::uint32_t>(tag & 0xFFFFFFFFu);
      if (slot != kBuilding) return RowAtSlot(slot);
      std::this_thread::yield();
      tag = cell.cache_tag.load(std::memory_order_acquire);
      continue;
    }
    if (!cell.cache_tag.compare_exchange_weak(
            tag, epoch_bits | kBuilding, std::memory_order_acq_rel, std::memory_order_acquire)) {
      continue;  // `tag` now holds the current value
    }
    std::uint32_t slot = 0;
    std::int32_t* out = RowPointer(next_row_.fetch_add(1, std::memory_order_relaxed), slot);
    if (cell.size == 0) {  // a cell nobody has seen yet (Observe): every particle sees none
      std::fill(out, out + leaves_.size(), -1);
      cell.cache_tag.store(epoch_bits | slot, std::memory_order_release);
      return out;
    }
    std::vector<std::int32_t>& scratch = scratch_->per_thread.local();
    if (scratch.size() < nodes_.size()) scratch.resize(nodes_.size());
    for (NodeId n : top_down_) scratch[n] = kUnset;
    const Entry* entries = Entries(cell);
    for (std::uint32_t j = 0; j < cell.size; ++j) {
      scratch[entries[j].node] = RowValue(static_cast<std::int32_t>(j), entries[j].stats);
    }
    for (NodeId n : top_down_) {
      if (scratch[n] == kUnset) {
        const NodeId parent = nodes_[n].parent;
        scratch[n] = parent == kNoNode ? -1 : scratch[parent];
      }
    }
    for (std::size_t p = 0; p < leaves_.size(); ++p) out[p] = scratch[leaves_[p]];
    cell.cache_tag.store(epoch_bits | slot, std::memory_order_release);
    return out;
  }
}

void AncestryMap::Observe(std::size_t particle, int cx, int cy, double chord_cells, bool hit) {
  const Cell* existing = FindCell(cx, cy);  // the common case: no growth check
  Cell& cell = existing != nullptr ? *const_cast<Cell*>(existing) : CellAt(cx, cy);
  ObserveCell(cell, PartitionOf(cx), particle, cx, cy, chord_cells, hit);
}

bool AncestryMap::ObserveInPartition(std::size_t partition, std::size_t particle, int cx, int cy,
                                     double chord_cells, bool hit) {
  const Cell* existing = FindCell(cx, cy);
  if (existing == nullptr) return false;
  ObserveCell(*const_cast<Cell*>(existing), partition, particle, cx, cy, chord_cells, hit);
  return true;
}

void AncestryMap::ObserveCell(Cell& cell, std::size_t partition, std::size_t particle, int cx,
                              int cy, double chord_cells, bool hit) {
  std::int32_t* row = const_cast<std::int32_t*>(Row(cell));
  const std::int32_t index = EntryIndex(row[particle]);
  const NodeId node = leaves_[particle];
  Entry* entries = Entries(cell);
  if (index >= 0 && entries[index].node == node) {
    AddObservation(entries[index].stats, chord_cells, hit);
    row[particle] = RowValue(index, entries[index].stats);
    // A marked cell has no entry with hits, so only a new hit can end its mark.
    if (hit) ClearFreeMark(cx, cy);
    return;
  }
  CellStats stats =
      StartingStats(index >= 0 ? &entries[index].stats : nullptr, prior_distance_cells_);
  AddObservation(stats, chord_cells, hit);
  std::vector<EntryRef>& refs = nodes_[node].refs[partition].list;
  if (refs.size() == refs.capacity()) GrowEntryList(refs, partition);
  const std::int32_t new_index =
      PushEntry(cell, partition, Entry{stats, node, static_cast<std::int32_t>(refs.size())});
  refs.push_back(EntryRef{cx, cy, new_index});
  row[particle] = RowValue(new_index, stats);
  ++live_entries_[partition].entries;
  // Hits copied from the visible entry mean the cell was not marked; a new hit ends a mark.
  if (hit) {
    ClearFreeMark(cx, cy);
  } else if (node == root_) {
    MarkFreeUnlessHits(cell, cx, cy);
  }
}

void AncestryMap::MarkFreeUnlessHits(const Cell& cell, int cx, int cy) {
  const Entry* entries = Entries(cell);
  for (std::uint32_t j = 0; j < cell.size; ++j) {
    if (entries[j].stats.hits > 0.0) return ClearFreeMark(cx, cy);
  }
  FreeBlockWord(cx, cy) |= BitInBlock(cx, cy);
}

// --- Inspection ----------------------------------------------------------------------------

AncestryMap::MemoryUse AncestryMap::Memory() const {
  MemoryUse use;
  for (const BlockPool<Entry>& pool : pools_) use.entry_blocks += pool.ReservedBytes();
  use.live_entries = EntryCount() * sizeof(Entry);
  for (const auto& tile : tiles_) use.tiles += tile ? sizeof(Tile) : 0;
  use.nodes = NodeBytes();
  for (const auto& chunk : chunk_storage_) {
    use.cache_rows += chunk ? chunk_ints_ * sizeof(std::int32_t) : 0;
  }
  for (const CellIndexTable& table : scratch_->parent_entries) use.merge_tables += table.Bytes();
  return use;
}

std::optional<CellStats> AncestryMap::SlowView(NodeId node, int cx, int cy) const {
  const Cell* cell = FindCell(cx, cy);
  if (cell == nullptr) return std::nullopt;
  const Entry* entries = Entries(*cell);
  for (NodeId n = node; n != kNoNode; n = nodes_[n].parent) {
    for (std::uint32_t j = 0; j < cell->size; ++j) {
      if (entries[j].node == n) return entries[j].stats;
    }
  }
  return std::nullopt;
}

std::string AncestryMap::CheckInvariants(const std::vector<NodeId>& leaves) const {
  std::ostringstream error;
  std::vector<char> is_leaf(nodes_.size(), 0);
  for (NodeId leaf : leaves) {
    if (!IsAlive(leaf)) return "particle leaf is not a live node";
    if (is_leaf[leaf]) return "two particles share a leaf";
    is_leaf[leaf] = 1;
  }
  std::size_t live = 0;
  std::size_t roots = 0;
  std::size_t refs_total = 0;
  for (std::size_t id = 0; id < nodes_.size(); ++id) {
    const Node& node = nodes_[id];
    if (!node.alive) continue;
    ++live;
    if (node.parent == kNoNode) ++roots;
    if (node.parent != kNoNode) {
      if (!IsAlive(node.parent)) return "node " + std::to_string(id) + " has a dead parent";
      const auto& siblings = nodes_[node.parent].children;
      if (std::count(siblings.begin(), siblings.end(), static_cast<NodeId>(id)) != 1) {
        return "node " + std::to_string(id) + " missing from its parent's children";
      }
    }
    if (node.children.empty() && !is_leaf[id]) {
      return "leaf node " + std::to_string(id) + " is not a current particle";
    }
    if (!node.children.empty() && is_leaf[id]) return "a particle's node has children";
    if (node.children.size() == 1) return "interior node " + std::to_string(id) + " has one child";
    for (NodeId child : node.children) {
      if (!IsAlive(child) || nodes_[child].parent != static_cast<NodeId>(id)) {
        return "node " + std::to_string(id) + " has a child that does not name it";
      }
    }
    for (std::size_t k = 0; k < kMaxPartitions; ++k) {
      const std::vector<EntryRef>& refs = node.refs[k].list;
      for (std::size_t s = 0; s < refs.size(); ++s) {
        const EntryRef& ref = refs[s];
        const Cell* cell = FindCell(ref.cx, ref.cy);
        if (cell == nullptr || ref.index < 0 ||
            static_cast<std::uint32_t>(ref.index) >= cell->size) {
          return "node " + std::to_string(id) + " lists a missing entry";
        }
        if (PartitionOf(ref.cx) != k || PartitionOfBlock(cell->block) != k) {
          return "node " + std::to_string(id) + " lists an entry in another partition's list";
        }
        const Entry& e = Entries(*cell)[ref.index];
        if (e.node != static_cast<NodeId>(id) || e.slot != static_cast<std::int32_t>(s)) {
          return "node " + std::to_string(id) + "'s entry list does not match the cell";
        }
      }
      refs_total += refs.size();
    }
  }
  if (live != live_nodes_) return "live node count is off";
  if (live > 0 && roots != 1) return "the tree does not have exactly one root";
  if (refs_total != EntryCount()) return "entry lists do not add up to the entry count";
  std::size_t entries_total = 0;
  for (const auto& tile : tiles_) {
    if (!tile) continue;
    for (const Cell& cell : tile->cells) {
      entries_total += cell.size;
      const Entry* entries = Entries(cell);
      for (std::uint32_t j = 0; j < cell.size; ++j) {
        const Entry& e = entries[j];
        if (!IsAlive(e.node)) return "an entry's node is dead";
        const std::vector<EntryRef>& owner_refs =
            nodes_[e.node].refs[PartitionOfBlock(cell.block)].list;
        if (e.slot < 0 || static_cast<std::size_t>(e.slot) >= owner_refs.size() ||
            owner_refs[e.slot].index != static_cast<std::int32_t>(j)) {
          return "an entry's back-pointer is wrong";
        }
        for (std::uint32_t k = j + 1; k < cell.size; ++k) {
          if (entries[k].node == e.node) return "two entries of one node in a cell";
        }
      }
    }
  }
  if (entries_total != EntryCount()) return "cells do not add up to the entry count";
  for (std::size_t t = 0; t < tiles_.size(); ++t) {
    if (!tiles_[t]) continue;
    const int tx = tile_x0_ + static_cast<int>(t % tiles_w_);
    const int ty = tile_y0_ + static_cast<int>(t / tiles_w_);
    for (int y = 0; y < kTileSize; ++y) {
      for (int x = 0; x < kTileSize; ++x) {
        const int cx = tx * kTileSize + x;
        const int cy = ty * kTileSize + y;
        if ((tiles_[t]->free_cells[BlockInTile(cx, cy)] & BitInBlock(cx, cy)) == 0) continue;
        const Cell& cell = tiles_[t]->cells[CellInTile(cx, cy)];
        const Entry* entries = Entries(cell);
        bool root_seen = false;
        for (std::uint32_t j = 0; j < cell.size; ++j) {
          if (entries[j].stats.hits > 0.0) return "a cell marked free holds an entry with hits";
          root_seen = root_seen || entries[j].node == root_;
        }
        if (!root_seen) return "a cell marked free holds no entry of the root";
      }
    }
  }
  return error.str();
}

}  // namespace dpslam
