#pragma once
// The plain reference DP-SLAM filter of the equivalence tests (DESIGN.md section 5): every
// particle owns a full copy of its map (a hash map cell -> CellStats), copied on resampling.
// It runs the same motion model, beam model, map update, culling, random streams and resampler
// as dpslam::DpSlam, but none of the ancestry-tree or observation-cache code; single-threaded.

#include <cstdint>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam::testing {

inline std::uint64_t CellKey(int cx, int cy) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) |
         static_cast<std::uint32_t>(cy);
}
inline int KeyX(std::uint64_t key) { return static_cast<int>(static_cast<std::uint32_t>(key >> 32)); }
inline int KeyY(std::uint64_t key) { return static_cast<int>(static_cast<std::uint32_t>(key)); }

class ReferenceFilter {
 public:
  using CellMap = std::unordered_map<std::uint64_t, CellStats>;
  struct Particle {
    Pose2 pose;
    CellMap map;
    std::vector<Pose2> path;  // one pose per iteration
  };

  explicit ReferenceFilter(const SlamOptions& options);

  // Same contract as DpSlam::ProcessScan; returns true if the scan was processed.
  bool ProcessScan(const LaserScan& scan);

  const IterationDetail& LastDetail() const { return detail_; }
  const std::vector<Particle>& particles() const { return particles_; }
  std::size_t BestParticle() const { return best_particle_; }
  // Cells whose statistics any particle read or changed in the last processed iteration.
  const std::unordered_set<std::uint64_t>& TouchedCells() const { return touched_; }
  std::vector<Pose2> EstimatedPoses() const;

 private:
  void AddScan(Particle& particle, const std::vector<Beam>& beams, const Pose2& mounting);

  SlamOptions options_;
  BeamModel model_;
  ScanGate gate_;
  CollapseDetector collapse_;
  ScanPoseBook book_;
  std::size_t iteration_ = 0;
  std::vector<Particle> particles_;
  std::vector<std::size_t> children_;
  std::size_t best_particle_ = 0;
  IterationDetail detail_;
  std::unordered_set<std::uint64_t> touched_;
};

}  // namespace dpslam::testing
