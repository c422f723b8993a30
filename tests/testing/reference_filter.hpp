#pragma once
// The plain reference DP-SLAM filter of the equivalence tests (DESIGN.md section 5): the
// library's own filter engine over a map backend in which every particle owns a full copy of its
// map (a hash map cell -> CellStats), copied when a particle branches. It shares the motion
// model, beam model, culling, random streams, resampler and tree rules with the product, and
// none of the ancestry-tree or observation-cache code, so that agreement proves that code.

#include <cstddef>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/pose.hpp"

namespace dpslam::testing {

inline std::uint64_t CellKey(int cx, int cy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
         static_cast<std::uint32_t>(cy);
}
inline int KeyX(std::uint64_t key) { return static_cast<int>(static_cast<std::uint32_t>(key >> 32)); }
inline int KeyY(std::uint64_t key) { return static_cast<int>(static_cast<std::uint32_t>(key)); }

// A MapBackend (filter_engine.hpp) of per-particle map copies. Lineages are never shared: a
// child copies its parent's map and path, and BeginEpoch forgets every lineage that is not a
// current particle, so tree compaction has nothing to do.
class CopyMapBackend {
 public:
  using NodeId = std::int32_t;
  using CellMap = std::unordered_map<std::uint64_t, CellStats>;
  static constexpr bool kConcurrentViews = false;  // View records the cells it reads

  // The memory budget (bytes, or a MemoryAccount shared by several maps) is not charged.
  template <class Budget = std::uint64_t>
  CopyMapBackend(std::size_t /*max_particles*/, double prior_distance_cells,
                 const Budget& /*budget*/ = Budget{})
      : prior_distance_cells_(prior_distance_cells) {}

  NodeId CreateRoot() { return Add(Lineage{}); }
  NodeId AddChild(NodeId parent) { return Add(lineages_.at(parent)); }
  void DeleteLineages(const std::vector<NodeId>&) {}
  void MergeOnlyChildren(std::vector<NodeId>&) {}
  void AppendPose(NodeId node, const Pose2& pose) { lineages_.at(node).path.push_back(pose); }
  void BeginEpoch(const std::vector<NodeId>& particles) {
    std::map<NodeId, Lineage> kept;
    for (NodeId node : particles) kept.emplace(node, std::move(lineages_.at(node)));
    lineages_ = std::move(kept);
    particles_ = particles;
  }
  const CellStats* View(std::size_t particle, int cx, int cy) const {
    const std::uint64_t key = CellKey(cx, cy);
    touched_.insert(key);
    const CellMap& map = MapOf(particle);
    const auto it = map.find(key);
    return it == map.end() ? nullptr : &it->second;
  }
  void Observe(std::size_t particle, int cx, int cy, double chord_cells, bool hit) {
    const std::uint64_t key = CellKey(cx, cy);
    touched_.insert(key);
    CellMap& map = lineages_.at(particles_[particle]).map;
    auto it = map.find(key);
    if (it == map.end()) it = map.emplace(key, StartingStats(nullptr, prior_distance_cells_)).first;
    AddObservation(it->second, chord_cells, hit);
  }
  std::vector<Pose2> Path(NodeId node) const { return lineages_.at(node).path; }
  template <class F>
  void ForEachCellOfLineage(NodeId node, F&& f) const {
    for (const auto& [key, stats] : lineages_.at(node).map) f(KeyX(key), KeyY(key), stats);
  }
  std::size_t NodeCount() const { return lineages_.size(); }
  std::size_t EntryCount() const {
    std::size_t entries = 0;
    for (const auto& [node, lineage] : lineages_) entries += lineage.map.size();
    return entries;
  }
  std::size_t CacheRows() const { return 0; }

  // --- For the tests ---
  const CellMap& MapOf(std::size_t particle) const { return lineages_.at(particles_[particle]).map; }
  // Cells that any particle read or changed since ClearTouched.
  const std::unordered_set<std::uint64_t>& TouchedCells() const { return touched_; }
  void ClearTouched() { touched_.clear(); }

 private:
  struct Lineage {
    CellMap map;
    std::vector<Pose2> path;
  };
  NodeId Add(Lineage lineage) {
    lineages_.emplace(next_id_, std::move(lineage));
    return next_id_++;
  }

  double prior_distance_cells_;
  std::map<NodeId, Lineage> lineages_;
  std::vector<NodeId> particles_;
  NodeId next_id_ = 0;
  mutable std::unordered_set<std::uint64_t> touched_;
};

using ReferenceFilter = BasicFlatFilter<CopyMapBackend>;

}  // namespace dpslam::testing
