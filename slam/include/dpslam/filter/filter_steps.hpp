#pragma once
// The steps of one DP-SLAM iteration that do not depend on how maps are stored, shared by the
// library filter (DpSlam) and the reference filter of the tests: the scan gate, proposal
// generation with one random stream per proposal, weight normalisation, and the bookkeeping
// that gives every scan fed a pose (DESIGN.md section 5).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "dpslam/filter/motion_model.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam {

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

// What one iteration did, in enough detail to compare two filters exactly.
struct IterationDetail {
  std::size_t iteration = 0;               // 0 = first scan (map initialised, no proposals)
  std::vector<Pose2> proposal_poses;       // robot (pivot) poses, metres
  std::vector<std::size_t> proposal_parents;  // particle index each proposal came from
  std::vector<double> log_weights;         // -infinity for culled proposals
  std::vector<std::size_t> kept;           // resampled proposals (increasing)
  std::vector<std::size_t> children;       // proposals each kept particle gets next iteration
  std::size_t after_cheap = 0;
  std::size_t after_full = 0;
  std::size_t recovery_proposals = 0;  // the last ones of proposal_poses (FilterOptions)
};

// Proposals for one iteration: particle j gets children[j] proposals, in particle order;
// proposal k uses the stream (seed, iteration, kMotion, k).
void GenerateProposals(const SlamOptions& options, std::uint64_t iteration,
                       const std::vector<Pose2>& particle_poses,
                       const std::vector<std::size_t>& children,
                       const OdometryIncrement& increment, std::vector<Pose2>& poses,
                       std::vector<std::size_t>& parents);

// The recovery proposals (FilterOptions::recovery_drop), appended to `poses` and `parents`:
// particle j gets recovery_factor x children[j], in particle order, each variable drawn around
// the model's mean with its outlier deviation; the k-th uses the stream (seed, iteration,
// kRecovery, k). Returns how many were appended.
std::size_t AppendRecoveryProposals(const SlamOptions& options, std::uint64_t iteration,
                                    const std::vector<Pose2>& particle_poses,
                                    const std::vector<std::size_t>& children,
                                    const OdometryIncrement& increment,
                                    std::vector<Pose2>& poses, std::vector<std::size_t>& parents);

// Tells when an iteration's scan match collapsed (FilterOptions::recovery_drop): its best log
// weight lies more than recovery_drop below the median best of the last recovery_window
// iterations. Never before a full window, never when recovery_drop is 0.
class CollapseDetector {
 public:
  explicit CollapseDetector(const FilterOptions& options)
      : drop_(options.recovery_drop), window_(options.recovery_window) {}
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
