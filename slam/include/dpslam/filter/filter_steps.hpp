#pragma once
// Small pieces of the DP-SLAM filters around the engine (filter_engine.hpp): the scan gate, the
// collapse detector of the recovery step, weight normalisation, and the bookkeeping that gives
// every scan fed a pose (DESIGN.md section 5).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "dpslam/filter/motion_model.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam {

// The gate rule (DESIGN.md section 5): a scan at odometry pose `now` is processed when the robot
// moved at least gate_distance_m or turned at least gate_angle_rad since `last_processed`.
bool PastGate(const Pose2& last_processed, const Pose2& now, double gate_distance_m,
              double gate_angle_rad);

// Decides which scans are processed: the first one, then any after gate_distance_m of travel or
// gate_angle_rad of turn (odometry) since the last processed scan.
class ScanGate {
 public:
  explicit ScanGate(const FilterOptions& options) : options_(options) {}
  // The odometry pose the filter uses for `scan` (the last known one if it has none).
  Pose2 OdometryOf(const LaserScan& scan) const;
  // True if `scan` should be processed; does not change state.
  bool ShouldProcess(const LaserScan& scan) const;
  // Records that `scan` was processed.
  void MarkProcessed(const LaserScan& scan);
  // Records any scan fed (keeps the last odometry for scans without one).
  void MarkSeen(const LaserScan& scan);
  bool started() const { return started_; }
  const Pose2& last_processed_odometry() const { return last_processed_; }

 private:
  FilterOptions options_;
  bool started_ = false;
  Pose2 last_processed_;
  Pose2 last_seen_;
};

// Tells when an iteration's scan match collapsed (FilterOptions::recovery_drop): its best log
// weight lies more than recovery_drop below the median best of the last recovery_window
// iterations. Never before a full window, never when recovery_drop is 0.
class CollapseDetector {
 public:
  CollapseDetector(double recovery_drop, std::size_t recovery_window)
      : drop_(recovery_drop), window_(recovery_window) {}
  bool Collapsed(double best_log_weight) const;
  // Records an iteration's best log weight (after any recovery).
  void Record(double best_log_weight);

 private:
  double drop_;
  std::size_t window_;
  std::deque<double> recent_;
};

// exp(log_weight - best), 0 for culled proposals; `best_index` receives the first best.
std::vector<double> RelativeWeights(const std::vector<double>& log_weights,
                                    std::size_t& best_index);

// Gives every scan fed a pose: processed scans take the estimate of their iteration, skipped
// scans the last processed pose composed with the odometry since.
class ScanPoseBook {
 public:
  // Records a scan fed: the iteration of the last processed scan and the odometry motion from
  // that scan's odometry to this one's (identity for a processed scan).
  void Add(std::size_t iteration, const Pose2& odometry_since) {
    iterations_.push_back(iteration);
    motions_.push_back(odometry_since);
  }
  std::size_t size() const { return iterations_.size(); }
  // The pose of every scan fed, given one estimated pose per iteration.
  std::vector<Pose2> Resolve(const std::vector<Pose2>& iteration_poses) const;

 private:
  std::vector<std::size_t> iterations_;
  std::vector<Pose2> motions_;
};

}  // namespace dpslam
