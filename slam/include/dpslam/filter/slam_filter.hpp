#pragma once
// The filter a mapping job runs, chosen at run time by FilterOptions::mode: the flat filter (the
// default) or the hierarchical filter. One interface for the tools and benchmarks;
// inside, each filter is a template over its map backend.

#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include "dpslam/filter/filter_engine.hpp"
#include "dpslam/filter/motion_learner.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam {

class SlamFilter {
 public:
  virtual ~SlamFilter() = default;
  // Feeds one scan; the scan level's statistics, or nullopt if the gate skipped it.
  virtual std::optional<IterationStats> ProcessScan(const LaserScan& scan) = 0;
  // After the last scan (the hierarchical filter closes its open segments).
  virtual void Finish() = 0;
  // After Finish(): one pose for every scan fed, and the map.
  virtual std::vector<Pose2> EstimatedPoses() const = 0;
  virtual OccupancyImage BestMap() const = 0;
  // The scan level's current particle poses (in the hierarchical filter, in the frame of the
  // scan level, which the levels above correct only at the end).
  virtual const std::vector<Pose2>& ParticlePoses() const = 0;
  // Level 0 is the scan level; the flat filter has only it.
  virtual std::size_t LevelCount() const = 0;
  virtual const std::vector<IterationStats>& Statistics(std::size_t level) const = 0;
  // The scan level's motion model: where it started and how it moved (null before a scan).
  virtual const MotionLearner* Motion() const = 0;
};

// Throws std::invalid_argument naming the field if `options` cannot be used.
std::unique_ptr<SlamFilter> MakeSlamFilter(const SlamOptions& options);

}  // namespace dpslam
