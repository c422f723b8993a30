#pragma once
// The flat DP-SLAM filter (DESIGN.md section 5; paper sections 2-3 and 7): the filter engine at
// the scan level, one scan per step. P particles over one map backend, S proposals per step drawn
// with the motion model from the odometry increment, culled in k interleaved passes (cheap window
// score first, then the full penetration likelihood), resampled in linear time with the
// P-distinct cap; the survivors add their scan to the map. The motion model is the
// MotionLearner's (its start resolved at the first scan, learning online where enabled), the
// laser's sigma ResolveLaserSigma's for the first scan (options() holds it from then on). A scan
// is processed after gate_distance_m or gate_angle_rad of odometry motion; every scan fed gets a
// pose.
//
// FlatFilter runs on the ancestry-tree map (the product; proposals are scored in parallel on all
// cores, bit-identical for any thread count). The tests run BasicFlatFilter over per-particle
// map copies (tests/testing/reference_filter.hpp) to prove the data structure.

#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "dpslam/filter/ancestry_map.hpp"
#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/filter_engine.hpp"
#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/filter/map_image.hpp"
#include "dpslam/filter/motion_learner.hpp"
#include "dpslam/filter/motion_model.hpp"
#include "dpslam/filter/parallel.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/filter/scan_level.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam {

// The options of the scan level's engine.
EngineOptions ScanLevelEngineOptions(const SlamOptions& options);

template <MapBackend Backend>
class BasicFlatFilter {
 public:
  using NodeId = typename Backend::NodeId;

  // Throws std::invalid_argument naming the field if `options` cannot be used.
  explicit BasicFlatFilter(const SlamOptions& options);

  // Feeds one scan (with its odometry). The first scan initialises the map at its odometry
  // pose; later scans are processed once the robot moved past the gate. Returns the step's
  // statistics, or nullopt if the scan was skipped by the gate.
  std::optional<IterationStats> ProcessScan(const LaserScan& scan);

  // The best particle's pose for every scan fed (robot pivot, metres/radians, map frame =
  // odometry frame at the first scan); skipped scans get the last processed pose composed with
  // the odometry since.
  std::vector<Pose2> EstimatedPoses() const;
  // The best particle's map (resolution 1 / cells_per_m; OccupancyFromCells).
  OccupancyImage BestMap() const;

  std::size_t ScansFed() const { return book_.size(); }
  const std::vector<IterationStats>& Statistics() const { return stats_; }
  const SlamOptions& options() const { return options_; }
  // The motion model in use and how it moved (null before the first scan).
  const MotionLearner* Motion() const { return learner_ ? &*learner_ : nullptr; }
  // A callback for diagnostics (one line per step); the library never prints.
  void SetLogger(std::function<void(const std::string&)> logger) { logger_ = std::move(logger); }

  // --- For tests ---
  const IterationDetail& LastDetail() const { return engine_.LastDetail(); }
  const Backend& Map() const { return engine_.backend(); }
  Backend& Map() { return engine_.backend(); }
  const std::vector<NodeId>& ParticleNodes() const { return engine_.Particles(); }
  const std::vector<Pose2>& ParticlePoses() const { return engine_.ParticlePoses(); }
  std::size_t BestParticle() const { return engine_.BestParticle(); }

 private:
  SlamOptions options_;
  ParallelExecutor executor_;
  FilterEngine<Backend> engine_;
  ScanGate gate_;
  ScanPoseBook book_;
  ScanLevelStep scan_level_;
  std::vector<IterationStats> stats_;
  std::optional<MotionLearner> learner_;  // from the first scan on
  std::function<void(const std::string&)> logger_;
};

using FlatFilter = BasicFlatFilter<AncestryMap>;
extern template class BasicFlatFilter<AncestryMap>;

// One line describing a step, for loggers.
std::string DescribeStep(const IterationStats& stats);

// --- Implementation ----------------------------------------------------------------------------

template <MapBackend Backend>
BasicFlatFilter<Backend>::BasicFlatFilter(const SlamOptions& options)
    : options_((options.Validate(), options)),
      executor_(options.filter.threads),
      engine_(ScanLevelEngineOptions(options), BeamModel(options.laser), executor_,
              options.filter.particles, options.laser.prior_distance_cells,
              options.filter.max_memory_bytes),
      gate_(options.filter) {}

template <MapBackend Backend>
std::optional<IterationStats> BasicFlatFilter<Backend>::ProcessScan(const LaserScan& scan) {
  const std::size_t scan_index = book_.size();
  const Pose2 odometry = gate_.OdometryOf(scan);
  if (!gate_.ShouldProcess(scan)) {
    book_.Add(engine_.iteration(), Between(gate_.last_processed_odometry(), odometry));
    gate_.MarkSeen(scan);
    return std::nullopt;
  }
  const auto start = std::chrono::steady_clock::now();
  IterationStats stats;
  stats.scan_index = scan_index;
  const StepObservation observation{
      {ObservedScan{PrepareBeams(scan, options_.laser), LaserMounting(scan, options_.laser), {}}}};
  scan_level_.Match(observation.scans[0], options_,
                    gate_.started() ? Between(gate_.last_processed_odometry(), odometry)
                                    : Pose2{},
                    executor_);
  if (!gate_.started()) {
    options_.laser.sigma_m = ResolveLaserSigma(options_.laser, scan.kind).sigma_m;
    engine_.SetModel(BeamModel(options_.laser));
    learner_.emplace(options_, scan.kind);
    engine_.Start(odometry, observation, stats);
  } else {
    scan_level_.Step(engine_, options_, *learner_, gate_.last_processed_odometry(), odometry,
                     observation, stats);
  }
  gate_.MarkProcessed(scan);
  gate_.MarkSeen(scan);
  book_.Add(engine_.iteration(), Pose2{});
  stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                 .count();
  stats_.push_back(stats);
  if (logger_) logger_(DescribeStep(stats));
  return stats;
}

template <MapBackend Backend>
std::vector<Pose2> BasicFlatFilter<Backend>::EstimatedPoses() const {
  if (!engine_.started()) return {};
  return book_.Resolve(engine_.BestPath());
}

template <MapBackend Backend>
OccupancyImage BasicFlatFilter<Backend>::BestMap() const {
  const double cpm = options_.laser.cells_per_m;
  const double prior = options_.laser.prior_distance_cells;
  if (!engine_.started()) return OccupancyFromCells([](auto&&) {}, cpm, prior);
  return LineageMap(engine_.backend(), engine_.Particles()[engine_.BestParticle()], cpm, prior);
}

}  // namespace dpslam
