#pragma once
// Hierarchical DP-SLAM (paper section 5; DESIGN.md section 5, "Hierarchical SLAM"): the scan
// level runs a fresh DP-SLAM filter over each short segment of the path (segment_scans processed
// scans), its map seeded by replaying the second half of the previous segment's best path and
// scans. The segment's best path and scans become one step of the level above, a filter over
// drift: each proposal perturbs its parent's pose once at the segment start (DriftSampler) and
// replays the segment's path; all scans of the segment are scored against that level's map
// before any of them updates it, with culling after each scan; the survivors add the segment's
// scans. The levels are the same FilterEngine with another observation, sampler and culling
// plan. With hierarchy.levels = 3 the second level is itself run over segments of
// segments_per_step of its steps, each of which becomes one step of the third, and so on: every
// level but the top one is fresh per segment and seeded by replay; the top one keeps its
// particles for the whole run, and its map is the map written.
//
// Every scan fed gets exactly one pose: a processed scan, the top level's best particle's pose
// for the step that holds it composed with the path inside that step; a skipped scan, the last
// processed pose composed with the odometry since. Call Finish() after the last scan: it hands
// the open segments up to the top level. Random streams carry the level (EngineOptions).
//
// Unseen ground. A segment's scans are scored against the high-level map before any of them is
// added (no double counting), so its later scans look at metres of ground that map has not
// seen but the segment's own earlier scans have. The scan level's prior for unseen cells (one
// stop per 8 m) then counts those cells once per beam that crosses them, 40 scans over: a
// no-return beam scores T_end, higher the fewer unseen cells it crosses, and a reading in
// unseen ground, divided by 1 - T_end, scores about one over the unseen length of its trace.
// Both favour the poses that pull a segment back onto the previous one. With the prior the step
// into a segment came out 2-31 % short on six of seven scenarios (BENCHMARKS.md, "The step
// between two segments"). So above the scan level unseen cells are no evidence either way: they
// stop nothing, and a reading that falls on unseen ground takes the mean log score of its
// scan's scored readings (BeamModel::unseen_is_unknown, CullProposals; hierarchy.unseen_prior
// restores the prior). The step into a segment is now 0.98-1.11 of the true one (BENCHMARKS.md,
// "Unseen ground above the scan level").

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include "dpslam/filter/ancestry_map.hpp"
#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/filter_engine.hpp"
#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/map_image.hpp"
#include "dpslam/filter/motion_learner.hpp"
#include "dpslam/filter/motion_model.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/filter/scan_level.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/occupancy_image.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/random.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam {

// A stretch of the robot's path as one level estimated it: one step of the level above.
struct Segment {
  StepObservation observation;  // its scans, end_T_robot relative to the segment's end
  Pose2 start_T_end;            // the motion from the segment's start to its end
  Pose2 end_pose;               // its end in the frame of the level that estimated it
  std::vector<std::size_t> scan_ids;  // the processed-scan number of each scan
};

// The proposal sampler above the scan level (DESIGN.md section 5): the parent's pose is
// perturbed once at the segment start (x and y by sigma_xy_m, the heading by sigma_theta_rad,
// three Gaussians in this order), then the segment's own motion is replayed from there.
struct DriftSampler {
  Pose2 start_T_end;
  double sigma_xy_m = 0.0;
  double sigma_theta_rad = 0.0;
  Pose2 operator()(const Pose2& parent, Random& rng) const {
    const double dx = sigma_xy_m * rng.Gaussian();
    const double dy = sigma_xy_m * rng.Gaussian();
    const double dtheta = sigma_theta_rad * rng.Gaussian();
    return Pose2{parent.x + dx, parent.y + dy, WrapAngle(parent.theta + dtheta)} * start_T_end;
  }
};

// The options of the engine at `level` (0 = the scan level) of the hierarchy.
EngineOptions HierarchyEngineOptions(const SlamOptions& options, std::size_t level);
// The beam model of `level`: the high levels use hierarchy.sigma_m and, unless
// hierarchy.unseen_prior, treat unseen cells as unknown (BeamModel::unseen_is_unknown).
BeamModel HierarchyBeamModel(const SlamOptions& options, std::size_t level);

template <MapBackend Backend>
class BasicHierarchicalFilter {
 public:
  using NodeId = typename Backend::NodeId;

  // Throws std::invalid_argument naming the field if `options` cannot be used.
  explicit BasicHierarchicalFilter(const SlamOptions& options);

  // Feeds one scan (FlatFilter::ProcessScan's contract); returns the scan level's statistics or
  // nullopt when the gate skipped the scan. Throws std::logic_error after Finish().
  std::optional<IterationStats> ProcessScan(const LaserScan& scan);
  // Hands the open segments to the levels above (after the last scan; idempotent).
  void Finish();

  // After Finish(): one pose for every scan fed (robot pivot, map frame = odometry frame at the
  // first scan). Throws std::logic_error before.
  std::vector<Pose2> EstimatedPoses() const;
  // After Finish(): the top level's best particle's map (OccupancyFromCells).
  OccupancyImage BestMap() const;

  std::size_t ScansFed() const { return book_.size(); }
  std::size_t LevelCount() const { return levels_.size(); }
  // The statistics of every step of `level` (0 = the scan level, every segment's engine).
  const std::vector<IterationStats>& Statistics(std::size_t level) const {
    return levels_.at(level).stats;
  }
  const SlamOptions& options() const { return options_; }
  // The scan level's motion model and how it moved (null before the first scan).
  const MotionLearner* Motion() const { return learner_ ? &*learner_ : nullptr; }
  // The scan level's current particles (in its own frame); empty before the first scan.
  const std::vector<Pose2>& ScanLevelParticlePoses() const {
    static const std::vector<Pose2> kNone;
    const auto& engine = levels_.front().engine;
    return engine == nullptr ? kNone : engine->ParticlePoses();
  }

  // --- For tests ---
  // The top level's engine (null before the first segment reached it) and its steps, in order
  // (their scans keep only their poses).
  const FilterEngine<Backend>* TopEngine() const { return levels_.back().engine.get(); }
  const std::vector<Segment>& TopUnits() const { return levels_.back().units; }

 private:
  struct Level {
    std::unique_ptr<FilterEngine<Backend>> engine;
    std::vector<Segment> units;    // what the engine took since it started (scans at level 0)
    bool started_by_replay = false;  // the engine's first path pose is a replay, not a unit
    std::vector<IterationStats> stats;
  };

  bool IsTop(std::size_t level) const { return level + 1 == levels_.size(); }
  std::size_t UnitsPerSegment(std::size_t level) const;
  // Gives `unit` to `level`: starts its engine or steps it; a full segment goes up.
  void Receive(std::size_t level, Segment unit, const Pose2* odometry_increment_from,
               std::size_t scan_index);
  // The segment of `level`'s units since its engine started, placed by the engine's best path.
  Segment CloseSegment(const Level& level) const;
  // Restarts `level`'s engine at the end of `closed`, its map the second half of `closed`.
  void StartByReplay(std::size_t level, const Segment& closed);
  std::unique_ptr<FilterEngine<Backend>> NewEngine(std::size_t level,
                                                   std::uint64_t first_iteration) const;
  void RequireFinished(const char* what) const;

  SlamOptions options_;
  ParallelExecutor executor_;
  ScanGate gate_;
  ScanPoseBook book_;
  // filter.max_memory_bytes, shared by every level's map (the maps live at the same time).
  std::shared_ptr<MemoryAccount> memory_;
  std::vector<Level> levels_;
  std::size_t processed_ = 0;               // processed scans so far
  std::vector<std::size_t> scan_index_of_;  // processed number -> index among the scans fed
  // The scan level's step (one for the run: the scan-to-scan match runs across segments).
  ScanLevelStep scan_level_;
  // The scan level's motion model: one for the run, learning across segments (each segment's
  // best path settles into its window when the segment closes).
  std::optional<MotionLearner> learner_;
  bool finished_ = false;
};

using HierarchicalFilter = BasicHierarchicalFilter<AncestryMap>;
extern template class BasicHierarchicalFilter<AncestryMap>;

// --- Implementation ----------------------------------------------------------------------------

template <MapBackend Backend>
BasicHierarchicalFilter<Backend>::BasicHierarchicalFilter(const SlamOptions& options)
    : options_((options.Validate(), options)),
      executor_(options.filter.threads),
      gate_(options.filter),
      memory_(std::make_shared<MemoryAccount>(options.filter.max_memory_bytes)),
      levels_(options.hierarchy.levels) {}

template <MapBackend Backend>
std::size_t BasicHierarchicalFilter<Backend>::UnitsPerSegment(std::size_t level) const {
  return level == 0 ? options_.hierarchy.segment_scans : options_.hierarchy.segments_per_step;
}

template <MapBackend Backend>
std::unique_ptr<FilterEngine<Backend>> BasicHierarchicalFilter<Backend>::NewEngine(
    std::size_t level, std::uint64_t first_iteration) const {
  EngineOptions engine_options = HierarchyEngineOptions(options_, level);
  engine_options.first_iteration = first_iteration;
  return std::make_unique<FilterEngine<Backend>>(
      engine_options, HierarchyBeamModel(options_, level), executor_, engine_options.particles,
      options_.laser.prior_distance_cells, memory_);
}

template <MapBackend Backend>
std::optional<IterationStats> BasicHierarchicalFilter<Backend>::ProcessScan(
    const LaserScan& scan) {
  if (finished_) throw std::logic_error("HierarchicalFilter::ProcessScan after Finish()");
  const Pose2 odometry = gate_.OdometryOf(scan);
  if (!gate_.ShouldProcess(scan)) {
    book_.Add(processed_ == 0 ? 0 : processed_ - 1,
              Between(gate_.last_processed_odometry(), odometry));
    gate_.MarkSeen(scan);
    return std::nullopt;
  }
  const std::size_t scan_index = book_.size();
  Segment unit;
  unit.observation.scans.push_back(
      ObservedScan{PrepareBeams(scan, options_.laser), LaserMounting(scan, options_.laser), {}});
  unit.end_pose = odometry;
  unit.scan_ids = {processed_};
  const Pose2 from = gate_.last_processed_odometry();
  const bool first = !gate_.started();
  scan_level_.Match(unit.observation.scans[0], options_,
                    first ? Pose2{} : Between(from, odometry), executor_);
  if (first) {
    // Every engine is made after this (NewEngine), so all use the resolved sigma.
    options_.laser.sigma_m = ResolveLaserSigma(options_.laser, scan.kind).sigma_m;
    learner_.emplace(options_, scan.kind);
  }
  Receive(0, std::move(unit), first ? nullptr : &from, scan_index);
  gate_.MarkProcessed(scan);
  gate_.MarkSeen(scan);
  book_.Add(processed_, Pose2{});
  scan_index_of_.push_back(scan_index);
  ++processed_;
  return levels_[0].stats.back();
}

template <MapBackend Backend>
void BasicHierarchicalFilter<Backend>::Receive(std::size_t level_index, Segment unit,
                                               const Pose2* odometry_from,
                                               std::size_t scan_index) {
  Level& level = levels_[level_index];
  const auto start = std::chrono::steady_clock::now();
  IterationStats stats;
  stats.scan_index = scan_index;
  if (level.engine == nullptr) {
    level.engine = NewEngine(level_index, 0);
    level.engine->Start(unit.end_pose, unit.observation, stats);
  } else if (level_index == 0) {
    // The scan level: FlatFilter's step.
    scan_level_.Step(*level.engine, options_, *learner_, *odometry_from, unit.end_pose,
                     unit.observation, stats);
  } else {
    // A level of the hierarchy: drift proposals, one culling pass per scan.
    std::vector<std::size_t> beams_per_scan;
    for (const ObservedScan& s : unit.observation.scans) beams_per_scan.push_back(s.beams.size());
    const double cpm = options_.laser.cells_per_m;
    const DriftSampler drift{unit.start_T_end, options_.hierarchy.drift_sigma_xy_cells / cpm,
                             options_.hierarchy.drift_sigma_theta_rad};
    level.engine->Step(unit.observation, CullingPlan::PerScan(beams_per_scan), drift, drift,
                       stats);
  }
  stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                 .count();
  level.stats.push_back(stats);
  if (IsTop(level_index)) {
    for (ObservedScan& s : unit.observation.scans) s.beams = {};  // only the poses are needed
  }
  level.units.push_back(std::move(unit));
  if (!IsTop(level_index) && level.units.size() == UnitsPerSegment(level_index)) {
    Segment closed = CloseSegment(level);
    if (level_index == 0) learner_->Settle(level.engine->BestPath());
    StartByReplay(level_index, closed);
    Receive(level_index + 1, std::move(closed), nullptr, scan_index);
  }
}

template <MapBackend Backend>
Segment BasicHierarchicalFilter<Backend>::CloseSegment(const Level& level) const {
  const std::vector<Pose2> path = level.engine->BestPath();
  const std::size_t offset = level.started_by_replay ? 1 : 0;
  const Pose2& end = path.back();
  Segment segment;
  segment.start_T_end = Between(path.front(), end);
  segment.end_pose = end;
  for (std::size_t j = 0; j < level.units.size(); ++j) {
    const Pose2 end_T_unit = Between(end, path[j + offset]);
    for (const ObservedScan& scan : level.units[j].observation.scans) {
      segment.observation.scans.push_back(
          ObservedScan{scan.beams, scan.robot_T_laser, RobotPoseAtScan(end_T_unit, scan)});
    }
    segment.scan_ids.insert(segment.scan_ids.end(), level.units[j].scan_ids.begin(),
                            level.units[j].scan_ids.end());
  }
  return segment;
}

// DESIGN.md section 5: the next segment's map is seeded by replaying the second half of the
// previous segment's best path and scans; the engine starts where that segment ended.
template <MapBackend Backend>
void BasicHierarchicalFilter<Backend>::StartByReplay(std::size_t level_index,
                                                     const Segment& closed) {
  Level& level = levels_[level_index];
  StepObservation replay;
  const std::size_t units = level.units.size();
  std::size_t first_scan = 0;
  for (std::size_t j = 0; j < units / 2; ++j) {
    first_scan += level.units[j].observation.scans.size();
  }
  replay.scans.assign(closed.observation.scans.begin() + static_cast<std::ptrdiff_t>(first_scan),
                      closed.observation.scans.end());
  const std::uint64_t next_iteration = level.engine->iteration() + 1;
  level.engine = NewEngine(level_index, next_iteration);
  IterationStats ignored;
  level.engine->Start(closed.end_pose, replay, ignored);
  level.units.clear();
  level.started_by_replay = true;
}

template <MapBackend Backend>
void BasicHierarchicalFilter<Backend>::Finish() {
  if (finished_) return;
  finished_ = true;
  for (std::size_t level = 0; level + 1 < levels_.size(); ++level) {
    Level& open = levels_[level];
    if (open.engine == nullptr || open.units.empty()) continue;
    Segment closed = CloseSegment(open);
    open.units.clear();
    const std::size_t scan_index = scan_index_of_.at(closed.scan_ids.back());
    Receive(level + 1, std::move(closed), nullptr, scan_index);
  }
}

template <MapBackend Backend>
void BasicHierarchicalFilter<Backend>::RequireFinished(const char* what) const {
  if (!finished_) {
    throw std::logic_error(std::string("HierarchicalFilter::") + what + " before Finish()");
  }
}

template <MapBackend Backend>
std::vector<Pose2> BasicHierarchicalFilter<Backend>::EstimatedPoses() const {
  RequireFinished("EstimatedPoses");
  const Level& top = levels_.back();
  if (top.engine == nullptr) return {};
  const std::vector<Pose2> path = top.engine->BestPath();
  std::vector<Pose2> processed(processed_);
  for (std::size_t j = 0; j < top.units.size(); ++j) {
    const Segment& unit = top.units[j];
    for (std::size_t i = 0; i < unit.scan_ids.size(); ++i) {
      processed.at(unit.scan_ids[i]) = RobotPoseAtScan(path[j], unit.observation.scans[i]);
    }
  }
  return book_.Resolve(processed);
}

template <MapBackend Backend>
OccupancyImage BasicHierarchicalFilter<Backend>::BestMap() const {
  RequireFinished("BestMap");
  const double cpm = options_.laser.cells_per_m;
  const double prior = options_.laser.prior_distance_cells;
  const FilterEngine<Backend>* top = TopEngine();
  if (top == nullptr) return OccupancyFromCells([](auto&&) {}, cpm, prior);
  return LineageMap(top->backend(), top->Particles()[top->BestParticle()], cpm, prior);
}

}  // namespace dpslam
