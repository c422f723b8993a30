#pragma once
// The DP-SLAM iteration, written once for every filter of the library (paper sections 2-3, 5
// and 7; DESIGN.md section 5): the flat filter, the reference filter of the tests (the same
// engine over per-particle map copies) and each level of the hierarchical filter.
//
// One step: every particle draws its share of the S proposals (its draw count from the last
// resampling) with the proposal sampler; the proposals are scored against their parents' maps
// in the passes of the culling plan; if the best weight collapsed against the recent median
// (FilterOptions::recovery_drop) wide recovery proposals are scored too; P distinct survivors are
// resampled in linear time; the ancestry tree is updated (lineages without survivors deleted,
// only children merged, a single survivor reusing its parent's node, paper section 3.5); and the
// survivors add the step's scans to their maps. All scans of a step are scored before any of
// them is added, so a segment never sees its own scans (no double counting, section 5).
//
// What differs between the users is a parameter, nothing else:
//  - the map backend (MapBackend below): AncestryMap (the product) or the tests' copies;
//  - the proposal sampler: any callable (const Pose2& parent, Random& rng) returning the
//    proposal's Pose2, or a Proposal with its importance factor (which is added to the map
//    likelihood's log weight), the motion model at the scan level, the drift model above it; a
//    second one for recovery;
//  - the observation (StepObservation: one scan, or a segment's scans with their poses) and
//    its CullingPlan (interleaved beam subsets with the cheap prepass, or one pass per scan);
//  - EngineOptions: sizes, culling threshold, seed and the level, which is part of every random
//    stream so that two levels with one seed never draw the same numbers.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/filter_steps.hpp"
#include "dpslam/filter/parallel.hpp"
#include "dpslam/filter/penetration_model.hpp"
#include "dpslam/filter/proposal.hpp"
#include "dpslam/filter/resampler.hpp"
#include "dpslam/pose.hpp"
#include "dpslam/random.hpp"

namespace dpslam {

// One scan of a step's observation.
struct ObservedScan {
  std::vector<Beam> beams;
  Pose2 robot_T_laser;  // the laser mounting
  // The robot's pose at this scan relative to its pose at the end of the step (the proposal):
  // the identity for the scan level, the low-level path inside a segment above it.
  Pose2 end_T_robot;
};

// What one step of a filter level observes: one scan, or the scans of a segment.
struct StepObservation {
  std::vector<ObservedScan> scans;
};

// Statistics of one step.
struct IterationStats {
  std::size_t iteration = 0;           // 0 = the first step, which initialises the map
  std::size_t scan_index = 0;          // the scan level: index of the scan among all scans fed
  std::size_t proposals = 0;           // S (0 for the first step), plus any recovery proposals
  std::size_t recovery_proposals = 0;  // drawn because the scan match collapsed
  std::size_t after_cheap = 0;         // proposals left after the cheap passes
  std::size_t after_full = 0;          // proposals left after the full passes
  std::size_t kept_distinct = 0;       // particles kept
  std::size_t ancestry_nodes = 0;
  std::size_t grid_entries = 0;
  std::size_t cache_rows = 0;  // cells whose cache row was built this step
  // The scan level drew scan-matched proposals: the scan match disagreed with the odometry
  // (MotionModelOptions::scan_match_share).
  bool scan_matched = false;
  double best_log_weight = 0.0;
  double ms = 0.0;  // wall time of the step
};

// What one step did, in enough detail to compare two filters exactly.
struct IterationDetail {
  std::size_t iteration = 0;                  // 0 = first step (map initialised, no proposals)
  std::vector<Pose2> proposal_poses;          // robot (pivot) poses at the step's end, metres
  std::vector<std::size_t> proposal_parents;  // particle index each proposal came from
  std::vector<double> log_weights;            // -infinity for culled proposals
  // The sampler's log importance factor of each proposal (Proposal), included in log_weights.
  std::vector<double> log_importance;
  std::vector<std::size_t> kept;              // resampled proposals (increasing)
  std::vector<std::size_t> draws;             // proposals each kept particle draws next step
  std::size_t after_cheap = 0;
  std::size_t after_full = 0;
  std::size_t recovery_proposals = 0;  // the last ones of proposal_poses
};

struct EngineOptions {
  std::size_t particles = 50;   // P, kept particles
  std::size_t samples = 500;    // S, proposals per step
  double cull_threshold = 13.0;  // log units below the best
  std::uint64_t seed = 1;
  std::uint32_t level = 0;             // 0 = the scan level; part of every random stream
  std::uint64_t first_iteration = 0;   // the first step's number (streams are keyed by it)
  double recovery_drop = 0.0;          // FilterOptions::recovery_drop (0: off)
  std::size_t recovery_window = 20;
  std::size_t recovery_factor = 4;
};

// Where the particles' maps live. Particles are lineages named by NodeId handles; within an
// epoch (BeginEpoch) the current particles are also numbered 0..n-1 for View and Observe.
//   CreateRoot(): the first lineage (empty map).  AddChild(h): a new lineage inheriting h's map.
//   DeleteLineages(hs): no lineage of hs has a survivor (they and their childless ancestors go).
//   MergeOnlyChildren(hs): compacts the tree; may rename handles in hs.
//   AppendPose(h, pose), Path(h): one pose per step of the lineage, root first.
//   View(p, cx, cy): what current particle p sees in a cell (nullptr: unseen); concurrent calls
//   are safe when kConcurrentViews.  Observe(p, cx, cy, chord, hit): adds one trace, serial.
template <class B>
concept MapBackend = requires(B b, const B cb, typename B::NodeId h,
                              std::vector<typename B::NodeId>& hs, std::size_t p, int c,
                              const Pose2& pose) {
  { B::kConcurrentViews } -> std::convertible_to<bool>;
  { b.CreateRoot() } -> std::same_as<typename B::NodeId>;
  { b.AddChild(h) } -> std::same_as<typename B::NodeId>;
  b.DeleteLineages(hs);
  b.MergeOnlyChildren(hs);
  b.AppendPose(h, pose);
  b.BeginEpoch(hs);
  { cb.View(p, c, c) } -> std::same_as<const CellStats*>;
  b.Observe(p, c, c, 1.0, true);
  { cb.Path(h) } -> std::same_as<std::vector<Pose2>>;
  { cb.NodeCount() } -> std::convertible_to<std::size_t>;
  { cb.EntryCount() } -> std::convertible_to<std::size_t>;
  { cb.CacheRows() } -> std::convertible_to<std::size_t>;
};

// A lookup (cx, cy) -> const CellStats* of what current particle p sees, for the likelihood:
// the backend's own StopViewOf(p) when it has one (a faster path whose answers have the same
// StopProbability as View's), else View.
template <class Backend>
auto StopViewOf(const Backend& backend, std::size_t particle) {
  if constexpr (requires { backend.StopViewOf(particle); }) {
    return backend.StopViewOf(particle);
  } else {
    return [&backend, particle](int cx, int cy) { return backend.View(particle, cx, cy); };
  }
}

template <MapBackend Backend>
class FilterEngine {
 public:
  using NodeId = typename Backend::NodeId;

  // `executor` must outlive the engine; `backend_args` construct the backend in place.
  template <class... BackendArgs>
  FilterEngine(const EngineOptions& options, const BeamModel& model,
               const ParallelExecutor& executor, BackendArgs&&... backend_args)
      : options_(options),
        model_(model),
        executor_(executor),
        backend_(std::forward<BackendArgs>(backend_args)...),
        collapse_(options.recovery_drop, options.recovery_window),
        iteration_(options.first_iteration) {
    if constexpr (requires { backend_.UsePartitions(std::size_t{1}, &executor_); }) {
      backend_.UsePartitions(executor_.Concurrency(), &executor_);
    }
  }

  // Starts with one particle at `pose` whose map is `observation` (its scans at their poses
  // relative to `pose`); `stats` receives the counters.
  void Start(const Pose2& pose, const StepObservation& observation, IterationStats& stats);

  // One step (see the file comment). `sampler` and `recovery_sampler` are called as
  // sampler(parent_pose, rng) and return a proposal's pose at the step's end.
  template <class Sampler>
  void Step(const StepObservation& observation, const CullingPlan& plan, const Sampler& sampler,
            const Sampler& recovery_sampler, IterationStats& stats);

  bool started() const { return !particles_.empty(); }
  std::uint64_t iteration() const { return iteration_; }
  const std::vector<NodeId>& Particles() const { return particles_; }
  const std::vector<Pose2>& ParticlePoses() const { return poses_; }
  std::size_t BestParticle() const { return best_; }
  // The best particle's pose after every step, root first.
  std::vector<Pose2> BestPath() const { return backend_.Path(particles_[best_]); }
  const IterationDetail& LastDetail() const { return detail_; }
  const Backend& backend() const { return backend_; }
  Backend& backend() { return backend_; }
  const BeamModel& model() const { return model_; }
  // Replaces the beam model; only before Start (the flat filter resolves the laser's sigma from
  // the first scan, ResolveLaserSigma). Throws std::logic_error once started.
  void SetModel(const BeamModel& model) {
    if (started()) throw std::logic_error("FilterEngine::SetModel after Start");
    model_ = model;
  }

 private:
  // Appends `factor` x draws_[j] proposals per particle j, in particle order; the k-th uses the
  // stream (seed, level, iteration, purpose, k). Returns how many were appended.
  template <class Sampler>
  std::size_t AppendProposals(const Sampler& sampler, std::size_t factor, StreamPurpose purpose);
  // Scores proposals [first, first + count) by `plan` into `log_weights`.
  CullingStats ScoreProposals(std::size_t first, std::size_t count,
                              const StepObservation& observation, const CullingPlan& plan,
                              std::vector<double>& log_weights);
  void UpdateTree(const ResampleResult& resampled);
  void AddToMap(const StepObservation& observation);
  // Fills update_traces_ with the step's traces in the map update's order.
  void CollectUpdateTraces(const StepObservation& observation);
  void AddToMapInPartitions();
  void FillCounters(IterationStats& stats) const;
  // Charges the scratch of a step with `proposals` proposals of `observation` to the backend's
  // memory budget, when it has one (AncestryMap::Charge), as a high-water mark: the proposals'
  // arrays, their laser poses and kept directions, and the map update's traces. Throws
  // MemoryBudgetError before the arrays grow past the budget.
  void ChargeStepScratch(std::size_t proposals, const StepObservation& observation);

  struct Direction {
    double c = 0.0;
    double s = 0.0;
    bool set = false;
  };
  // The cheap passes keep each (proposal, beam) direction for the full passes only while there
  // are at most this many (48 MiB); past it both compute it, with the same value. Large S would
  // otherwise hold S x beams of them (4 GiB at a million proposals).
  static constexpr std::size_t kMaxKeptDirections = std::size_t{1} << 21;
  // What ChargeStepScratch counts for each proposal besides its laser poses and directions:
  // pose, parent, importance, weights (log and relative), with room for the arrays' growth.
  static constexpr double kScratchBytesPerProposal = 128.0;
  double scratch_bytes_charged_ = 0.0;

  EngineOptions options_;
  BeamModel model_;
  const ParallelExecutor& executor_;
  Backend backend_;
  CollapseDetector collapse_;
  std::uint64_t iteration_;
  std::vector<NodeId> particles_;  // particle -> lineage
  std::vector<Pose2> poses_;       // particle -> robot pose at the end of the last step
  std::vector<std::size_t> draws_;  // particle -> proposals it draws in the next step
  std::size_t best_ = 0;
  IterationDetail detail_;
  // Scoring scratch, per (proposal, scan) and (proposal, beam), reused across steps.
  std::vector<Pose2> lasers_;  // laser poses in cells
  std::vector<Direction> directions_;
  std::vector<std::size_t> beam_offsets_;
  std::vector<Pose2> update_lasers_;  // CollectUpdateTraces: particle -> laser pose at the scan
  // The map update's traces of the step, in order: origin (cells), direction, beam, particle.
  struct Trace {
    double x = 0.0, y = 0.0, c = 0.0, s = 0.0;
    const Beam* beam = nullptr;
    std::size_t particle = 0;
  };
  std::vector<Trace> update_traces_;
  // AddToMapInPartitions: by partition, the observations of cells whose tile did not exist.
  struct DeferredObservation {
    std::size_t particle = 0;
    int cx = 0, cy = 0;
    double chord = 0.0;
    bool hit = false;
  };
  std::vector<std::vector<DeferredObservation>> deferred_;
};

// The robot's pose at `scan` for a step that ends at `end`: exactly `end` for the scan level.
inline Pose2 RobotPoseAtScan(const Pose2& end, const ObservedScan& scan) {
  return scan.end_T_robot == Pose2{} ? end : end * scan.end_T_robot;
}

// --- Implementation ----------------------------------------------------------------------------

template <MapBackend Backend>
void FilterEngine<Backend>::Start(const Pose2& pose, const StepObservation& observation,
                                  IterationStats& stats) {
  const NodeId root = backend_.CreateRoot();
  backend_.AppendPose(root, pose);
  particles_ = {root};
  poses_ = {pose};
  draws_ = {options_.samples};
  best_ = 0;
  detail_ = IterationDetail{};
  detail_.iteration = iteration_;
  detail_.kept = {0};
  detail_.draws = draws_;
  backend_.BeginEpoch(particles_);
  AddToMap(observation);
  FillCounters(stats);
}

template <MapBackend Backend>
template <class Sampler>
std::size_t FilterEngine<Backend>::AppendProposals(const Sampler& sampler, std::size_t factor,
                                                   StreamPurpose purpose) {
  std::size_t k = 0;
  for (std::size_t j = 0; j < particles_.size(); ++j) {
    for (std::size_t c = 0; c < factor * draws_[j]; ++c, ++k) {
      Random rng = Random::Stream(options_.seed, options_.level, iteration_, purpose, k);
      const Proposal proposal = AsProposal(sampler(poses_[j], rng));
      detail_.proposal_poses.push_back(proposal.pose);
      detail_.log_importance.push_back(proposal.log_importance);
      detail_.proposal_parents.push_back(j);
    }
  }
  return k;
}

template <MapBackend Backend>
CullingStats FilterEngine<Backend>::ScoreProposals(std::size_t first, std::size_t count,
                                                   const StepObservation& observation,
                                                   const CullingPlan& plan,
                                                   std::vector<double>& log_weights) {
  const double cpm = model_.cells_per_m;
  const std::size_t num_scans = observation.scans.size();
  lasers_.resize((first + count) * num_scans);
  for (std::size_t i = first; i < first + count; ++i) {
    for (std::size_t s = 0; s < num_scans; ++s) {
      const ObservedScan& scan = observation.scans[s];
      const Pose2 laser =
          LaserPose(RobotPoseAtScan(detail_.proposal_poses[i], scan), scan.robot_T_laser);
      lasers_[i * num_scans + s] = {laser.x * cpm, laser.y * cpm, laser.theta};
    }
  }
  // World beam directions, kept from the cheap passes for the full passes of the same beam
  // (only then is one computed twice); slot (i, beam) is only touched by the task scoring
  // proposal i, so the lazy fill is race-free.
  std::size_t total_beams = 0;
  beam_offsets_.clear();
  for (const ObservedScan& scan : observation.scans) {
    beam_offsets_.push_back(total_beams);
    total_beams += scan.beams.size();
  }
  const bool keep_directions =
      plan.cheap_first && (first + count) * total_beams <= kMaxKeptDirections;
  if (keep_directions) {
    if (first == 0) directions_.clear();
    directions_.resize((first + count) * total_beams);
  }
  const Backend& backend = backend_;
  auto score = [&](std::size_t local, BeamRef ref, bool cheap) {
    const std::size_t i = first + local;
    const Beam& beam = observation.scans[ref.scan].beams[ref.beam];
    if (cheap && beam.no_return) return 1.0;  // CheapBeamScore's value for no-return beams
    const std::size_t particle = detail_.proposal_parents[i];
    const auto lookup = StopViewOf(backend, particle);
    const Pose2& laser = lasers_[i * num_scans + ref.scan];
    double c, s;
    if (keep_directions) {
      Direction& d = directions_[i * total_beams + beam_offsets_[ref.scan] + ref.beam];
      if (!d.set) {
        const double angle = laser.theta + beam.angle_rad;
        d = {std::cos(angle), std::sin(angle), true};
      }
      c = d.c;
      s = d.s;
    } else {
      const double angle = laser.theta + beam.angle_rad;
      c = std::cos(angle);
      s = std::sin(angle);
    }
    return cheap ? CheapBeamScore(lookup, model_, laser.x, laser.y, c, s, beam)
                 : FullBeamLikelihood(lookup, model_, laser.x, laser.y, c, s, beam);
  };
  auto for_each = [this](std::size_t n, const auto& body) {
    if (Backend::kConcurrentViews) {
      executor_.For(n, body);
    } else {
      for (std::size_t i = 0; i < n; ++i) body(i);
    }
  };
  auto has_reading = [&observation](BeamRef ref) {
    return !observation.scans[ref.scan].beams[ref.beam].no_return;
  };
  return CullProposals(count, plan, options_.cull_threshold, score, for_each, log_weights,
                       model_.unseen_is_unknown, has_reading);
}

template <MapBackend Backend>
template <class Sampler>
void FilterEngine<Backend>::Step(const StepObservation& observation, const CullingPlan& plan,
                                 const Sampler& sampler, const Sampler& recovery_sampler,
                                 IterationStats& stats) {
  ++iteration_;
  detail_ = IterationDetail{};
  detail_.iteration = iteration_;
  ChargeStepScratch(options_.samples, observation);
  const std::size_t n = AppendProposals(sampler, 1, StreamPurpose::kMotion);
  CullingStats culling = ScoreProposals(0, n, observation, plan, detail_.log_weights);
  if (collapse_.Collapsed(
          *std::max_element(detail_.log_weights.begin(), detail_.log_weights.end()))) {
    // The match collapsed (a bump?): also score wide proposals (FilterOptions::recovery_drop).
    ChargeStepScratch(n + options_.recovery_factor * n, observation);
    detail_.recovery_proposals =
        AppendProposals(recovery_sampler, options_.recovery_factor, StreamPurpose::kRecovery);
    std::vector<double> recovery_weights;
    const CullingStats more =
        ScoreProposals(n, detail_.recovery_proposals, observation, plan, recovery_weights);
    detail_.log_weights.insert(detail_.log_weights.end(), recovery_weights.begin(),
                               recovery_weights.end());
    culling.after_cheap += more.after_cheap;
    culling.after_full += more.after_full;
  }
  detail_.after_cheap = culling.after_cheap;
  detail_.after_full = culling.after_full;
  // The samplers' importance factors (0 for the motion model's own proposals; culled proposals
  // stay at -infinity).
  for (std::size_t i = 0; i < detail_.log_weights.size(); ++i) {
    if (detail_.log_importance[i] != 0.0) detail_.log_weights[i] += detail_.log_importance[i];
  }

  std::size_t best_proposal = 0;
  const std::vector<double> weights = RelativeWeights(detail_.log_weights, best_proposal);
  collapse_.Record(detail_.log_weights[best_proposal]);
  Random rng =
      Random::Stream(options_.seed, options_.level, iteration_, StreamPurpose::kResample, 0);
  const ResampleResult resampled = Resample(weights, options_.samples, options_.particles, rng);
  detail_.kept = resampled.kept;
  detail_.draws = resampled.draws;
  UpdateTree(resampled);
  AddToMap(observation);

  stats.proposals = detail_.proposal_poses.size();
  stats.recovery_proposals = detail_.recovery_proposals;
  stats.after_cheap = culling.after_cheap;
  stats.after_full = culling.after_full;
  stats.best_log_weight = detail_.log_weights[best_proposal];
  FillCounters(stats);
}

// Paper sections 3.4-3.5: delete lineages without survivors, merge only children, then add the
// new particles (a parent with one survivor is reused in place, which is the merge of that
// survivor into it). The best particle is the kept proposal with the highest weight (the first
// one on ties).
template <MapBackend Backend>
void FilterEngine<Backend>::UpdateTree(const ResampleResult& resampled) {
  std::vector<std::size_t> survivors(particles_.size(), 0);
  for (std::size_t k : resampled.kept) ++survivors[detail_.proposal_parents[k]];
  std::vector<NodeId> dead;
  for (std::size_t q = 0; q < particles_.size(); ++q) {
    if (survivors[q] == 0) dead.push_back(particles_[q]);
  }
  backend_.DeleteLineages(dead);
  backend_.MergeOnlyChildren(particles_);
  std::vector<NodeId> next_particles;
  std::vector<Pose2> next_poses;
  next_particles.reserve(resampled.kept.size());
  next_poses.reserve(resampled.kept.size());
  best_ = 0;
  for (std::size_t j = 0; j < resampled.kept.size(); ++j) {
    const std::size_t k = resampled.kept[j];
    const std::size_t q = detail_.proposal_parents[k];
    const NodeId node = survivors[q] == 1 ? particles_[q] : backend_.AddChild(particles_[q]);
    backend_.AppendPose(node, detail_.proposal_poses[k]);
    next_particles.push_back(node);
    next_poses.push_back(detail_.proposal_poses[k]);
    if (detail_.log_weights[k] > detail_.log_weights[resampled.kept[best_]]) best_ = j;
  }
  particles_ = std::move(next_particles);
  poses_ = std::move(next_poses);
  draws_ = resampled.draws;
  backend_.BeginEpoch(particles_);
}

// DESIGN.md section 5, "Map update of one beam", for every particle, scan and beam.
template <MapBackend Backend>
void FilterEngine<Backend>::AddToMap(const StepObservation& observation) {
  CollectUpdateTraces(observation);
  if constexpr (requires { backend_.ObserveInPartition(0, 0, 0, 0, 1.0, true); }) {
    if (backend_.Partitions() > 1) {
      AddToMapInPartitions();
      return;
    }
  }
  for (const Trace& t : update_traces_) {
    TraceBeamUpdate(model_, t.x, t.y, t.c, t.s, *t.beam,
                    [&](int cx, int cy, double chord, bool hit) {
                      backend_.Observe(t.particle, cx, cy, chord, hit);
                    });
  }
}

// Beam by beam across the particles: one beam's traces of consecutive particles (mostly of one
// parent, a little apart) cross nearly the same cells one after another, so each cell's entries
// and cache row are still in the processor's cache for the next particle (BENCHMARKS.md, "A row
// marks the cells seen without hits; the map update beam by beam"). A particle only writes its
// own lineage's entries and reads its ancestors', which no other particle writes, and each
// particle's traces keep their order (scan by scan, beam by beam), so every entry sums the same
// chords in the same order as particle by particle.
template <MapBackend Backend>
void FilterEngine<Backend>::CollectUpdateTraces(const StepObservation& observation) {
  const double cpm = model_.cells_per_m;
  update_traces_.clear();
  for (const ObservedScan& scan : observation.scans) {
    update_lasers_.clear();
    for (std::size_t p = 0; p < particles_.size(); ++p) {
      update_lasers_.push_back(LaserPose(RobotPoseAtScan(poses_[p], scan), scan.robot_T_laser));
    }
    for (const Beam& beam : scan.beams) {
      for (std::size_t p = 0; p < particles_.size(); ++p) {
        const Pose2& laser = update_lasers_[p];
        const double angle = laser.theta + beam.angle_rad;
        update_traces_.push_back(
            {laser.x * cpm, laser.y * cpm, std::cos(angle), std::sin(angle), &beam, p});
      }
    }
  }
}

// The map update on a map whose grid is dealt to partitions (AncestryMap::UsePartitions): every
// partition walks all the step's traces, in AddToMap's order, and observes the cells it owns,
// the partitions in parallel. A cell belongs to one partition, so it gets the same observations
// in the same order as from the serial update. A cell whose tile does not exist yet (the robot
// sees new ground) is refused as a whole until the tile is allocated, so its observations are
// kept, in order, and replayed with Observe after the parallel pass.
template <MapBackend Backend>
void FilterEngine<Backend>::AddToMapInPartitions() {
  const std::size_t partitions = backend_.Partitions();
  deferred_.resize(partitions);
  executor_.For(
      partitions,
      [&](std::size_t k) {
        std::vector<DeferredObservation>& deferred = deferred_[k];
        deferred.clear();
        for (const Trace& t : update_traces_) {
          TraceBeamUpdate(model_, t.x, t.y, t.c, t.s, *t.beam,
                          [&](int cx, int cy, double chord, bool hit) {
                            if (backend_.PartitionOf(cx) == k &&
                                !backend_.ObserveInPartition(k, t.particle, cx, cy, chord, hit)) {
                              deferred.push_back({t.particle, cx, cy, chord, hit});
                            }
                          });
        }
      },
      1);
  for (const std::vector<DeferredObservation>& deferred : deferred_) {
    for (const DeferredObservation& d : deferred) {
      backend_.Observe(d.particle, d.cx, d.cy, d.chord, d.hit);
    }
  }
}

template <MapBackend Backend>
void FilterEngine<Backend>::ChargeStepScratch(std::size_t proposals,
                                              const StepObservation& observation) {
  if constexpr (requires { backend_.Charge(1.0, ""); }) {
    double beams = 0.0;
    for (const ObservedScan& scan : observation.scans) {
      beams += static_cast<double>(scan.beams.size());
    }
    const double count = static_cast<double>(proposals);
    const double bytes =
        count * (kScratchBytesPerProposal +
                 static_cast<double>(observation.scans.size()) * sizeof(Pose2)) +
        std::min(count * beams, static_cast<double>(kMaxKeptDirections)) * sizeof(Direction) +
        static_cast<double>(options_.particles) * beams * sizeof(Trace);
    if (bytes <= scratch_bytes_charged_) return;
    backend_.Charge(bytes - scratch_bytes_charged_, "the step's proposals and traces");
    scratch_bytes_charged_ = bytes;
  }
}

template <MapBackend Backend>
void FilterEngine<Backend>::FillCounters(IterationStats& stats) const {
  stats.iteration = iteration_;
  stats.kept_distinct = particles_.size();
  stats.ancestry_nodes = backend_.NodeCount();
  stats.grid_entries = backend_.EntryCount();
  stats.cache_rows = backend_.CacheRows();
}

}  // namespace dpslam
