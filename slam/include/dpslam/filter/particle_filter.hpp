#pragma once
// The flat DP-SLAM filter (DESIGN.md section 5; paper sections 2-3 and 7): P particles over one
// ancestry-tree map, S proposals per iteration drawn with the motion model, culled in k passes
// (cheap window score, then full penetration likelihood), resampled in linear time with the
// P-distinct cap; the survivors add their scans to the map. Proposals are evaluated in parallel
// on all cores; results are bit-identical for any thread count.

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dpslam/filter/ancestry_map.hpp"
#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/occupancy_image.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam {

// Statistics of one processed scan.
struct IterationStats {
  std::size_t iteration = 0;      // 0 = the first scan, which initialises the map
  std::size_t scan_index = 0;     // index of the scan among all scans fed
  std::size_t proposals = 0;      // S (0 for the first scan), plus any recovery proposals
  std::size_t recovery_proposals = 0;  // drawn because the scan match collapsed
  std::size_t after_cheap = 0;    // proposals left after the cheap passes
  std::size_t after_full = 0;     // proposals left after the full passes
  std::size_t kept_distinct = 0;  // particles kept
  std::size_t ancestry_nodes = 0;
  std::size_t grid_entries = 0;
  std::size_t cache_rows = 0;     // cells whose cache row was built this iteration
  double best_log_weight = 0.0;
  double ms = 0.0;                // wall time of the iteration
};

class DpSlam {
 public:
  // Throws std::invalid_argument naming the field if `options` cannot be used.
  explicit DpSlam(const SlamOptions& options);
  ~DpSlam();
  DpSlam(const DpSlam&) = delete;
  DpSlam& operator=(const DpSlam&) = delete;

  // Feeds one scan (with its odometry). The first scan initialises the map at its odometry
  // pose; later scans are processed once the robot moved past the gate. Returns the
  // iteration's statistics, or nullopt if the scan was skipped by the gate.
  std::optional<IterationStats> ProcessScan(const LaserScan& scan);

  // The best particle's pose for every scan fed (robot pivot, metres/radians, map frame =
  // odometry frame at the first scan); skipped scans get the last processed pose composed with
  // the odometry since.
  std::vector<Pose2> EstimatedPoses() const;
  // The best particle's map (resolution 1 / cells_per_m, map_server convention): a cell its
  // lineage observed has value round(254 (1 - p)) with p = OccupancyProbability (the chance a
  // beam crossing the cell stops there, from the observations alone), so walls are black (0),
  // traversed space white (254); 205 (unknown) only where the lineage saw nothing (an observed
  // cell never takes 205: it becomes 204). map.yaml keeps map_server's occupied_thresh 0.65
  // (occupied: a crossing beam stops with p >= 0.65, rate >= 1.05 stops per cell) and
  // free_thresh 0.196.
  OccupancyImage BestMap() const;

  std::size_t ScansFed() const { return book_.size(); }
  const std::vector<IterationStats>& Statistics() const { return stats_; }
  const SlamOptions& options() const { return options_; }
  // A callback for diagnostics (one line per iteration); the library never prints.
  void SetLogger(std::function<void(const std::string&)> logger) { logger_ = std::move(logger); }

  // --- For tests ---
  const IterationDetail& LastDetail() const { return detail_; }
  const AncestryMap& Map() const { return *map_; }
  const std::vector<AncestryMap::NodeId>& ParticleNodes() const { return leaves_; }
  const std::vector<Pose2>& ParticlePoses() const { return poses_; }
  std::size_t BestParticle() const { return best_particle_; }

 private:
  void Initialise(const LaserScan& scan, const Pose2& odometry);
  void Iterate(const LaserScan& scan, const Pose2& odometry, IterationStats& stats);
  void AddScansToMap(const std::vector<Beam>& beams, const Pose2& mounting);
  template <class Body>
  void ParallelFor(std::size_t n, Body&& body);

  SlamOptions options_;
  BeamModel model_;
  std::unique_ptr<AncestryMap> map_;
  struct Parallel;
  std::unique_ptr<Parallel> parallel_;
  ScanGate gate_;
  CollapseDetector collapse_;
  ScanPoseBook book_;
  std::size_t iteration_ = 0;
  std::vector<AncestryMap::NodeId> leaves_;  // particle -> ancestry leaf
  std::vector<Pose2> poses_;                 // particle -> robot pose
  std::vector<std::size_t> children_;        // particle -> proposals next iteration
  std::size_t best_particle_ = 0;
  std::vector<IterationStats> stats_;
  IterationDetail detail_;
  std::function<void(const std::string&)> logger_;
};

// Builds an occupancy image (see DpSlam::BestMap) over the cells `for_each_cell` reports:
// `for_each_cell(f)` must call f(cx, cy, const CellStats&) once per observed cell.
template <class ForEachCell>
OccupancyImage OccupancyFromCells(ForEachCell&& for_each_cell, double cells_per_m,
                                  double prior_distance_cells);

}  // namespace dpslam

#include <algorithm>
#include <climits>
#include <cmath>

namespace dpslam {

template <class ForEachCell>
OccupancyImage OccupancyFromCells(ForEachCell&& for_each_cell, double cells_per_m,
                                  double prior_distance_cells) {
  int min_x = INT_MAX, min_y = INT_MAX, max_x = INT_MIN, max_y = INT_MIN;
  for_each_cell([&](int cx, int cy, const CellStats&) {
    min_x = std::min(min_x, cx);
    min_y = std::min(min_y, cy);
    max_x = std::max(max_x, cx);
    max_y = std::max(max_y, cy);
  });
  OccupancyImage image;
  image.resolution_m = 1.0 / cells_per_m;
  if (min_x > max_x) return image;
  constexpr int kMargin = 2;
  min_x -= kMargin;
  min_y -= kMargin;
  max_x += kMargin;
  max_y += kMargin;
  image.width = max_x - min_x + 1;
  image.height = max_y - min_y + 1;
  image.origin_x_m = min_x / cells_per_m;
  image.origin_y_m = min_y / cells_per_m;
  image.pixels.assign(static_cast<std::size_t>(image.width) * image.height,
                      OccupancyImage::kUnknown);
  for_each_cell([&](int cx, int cy, const CellStats& stats) {
    const double p = OccupancyProbability(stats, prior_distance_cells);
    const int col = cx - min_x;
    const int row = max_y - cy;
    auto value = static_cast<std::uint8_t>(std::lround(254.0 * (1.0 - p)));
    if (value == OccupancyImage::kUnknown) value = OccupancyImage::kUnknown - 1;  // observed
    image.pixels[static_cast<std::size_t>(row) * image.width + col] = value;
  });
  return image;
}

}  // namespace dpslam
