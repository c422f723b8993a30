#include "dpslam/filter/particle_filter.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <sstream>

#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/resampler.hpp"

namespace dpslam {

struct DpSlam::Parallel {
  explicit Parallel(std::size_t threads)
      : arena(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads)) {}
  tbb::task_arena arena;
};

DpSlam::DpSlam(const SlamOptions& options)
    : options_((options.Validate(), options)),
      model_(options.laser),
      map_(std::make_unique<AncestryMap>(options.filter.particles,
                                         options.laser.prior_distance_cells,
                                         options.filter.max_memory_bytes)),
      parallel_(std::make_unique<Parallel>(options.filter.threads)),
      gate_(options.filter),
      collapse_(options.filter) {}

DpSlam::~DpSlam() = default;

template <class Body>
void DpSlam::ParallelFor(std::size_t n, Body&& body) {
  if (options_.filter.threads == 1) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  parallel_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) body(i);
                      });
  });
}

std::optional<IterationStats> DpSlam::ProcessScan(const LaserScan& scan) {
  const std::size_t scan_index = book_.size();
  const Pose2 odometry = gate_.OdometryOf(scan);
  if (!gate_.ShouldProcess(scan)) {
    book_.Add(iteration_, Between(gate_.last_processed_odometry(), odometry));
    gate_.MarkSeen(scan);
    return std::nullopt;
  }
  const auto start = std::chrono::steady_clock::now();
  IterationStats stats;
  stats.scan_index = scan_index;
  if (!gate_.started()) {
    Initialise(scan, odometry);
  } else {
    ++iteration_;
    Iterate(scan, odometry, stats);
  }
  gate_.MarkProcessed(scan);
  gate_.MarkSeen(scan);
  book_.Add(iteration_, Pose2{});
  stats.iteration = iteration_;
  stats.kept_distinct = leaves_.size();
  stats.ancestry_nodes = map_->NodeCount();
  stats.grid_entries = map_->EntryCount();
  stats.cache_rows = map_->CacheRows();
  stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                 .count();
  stats_.push_back(stats);
  if (logger_) {
    std::ostringstream line;
    line << "iteration " << stats.iteration << ": " << stats.proposals << " proposals, "
         << stats.after_cheap << " after cheap, " << stats.after_full << " after full, "
         << stats.kept_distinct << " kept, " << stats.ancestry_nodes << " nodes, "
         << stats.grid_entries << " entries, " << stats.ms << " ms";
    logger_(line.str());
  }
  return stats;
}

void DpSlam::Initialise(const LaserScan& scan, const Pose2& odometry) {
  const AncestryMap::NodeId root = map_->CreateRoot();
  map_->AppendPose(root, odometry);
  leaves_ = {root};
  poses_ = {odometry};
  children_ = {options_.filter.Samples()};
  best_particle_ = 0;
  detail_ = IterationDetail{};
  detail_.kept = {0};
  detail_.children = children_;
  map_->BeginEpoch(leaves_);
  AddScansToMap(PrepareBeams(scan, options_.laser), LaserMounting(scan, options_.laser));
}

void DpSlam::Iterate(const LaserScan& scan, const Pose2& odometry, IterationStats& stats) {
  const FilterOptions& filter = options_.filter;
  const double cpm = options_.laser.cells_per_m;
  const std::vector<Beam> beams = PrepareBeams(scan, options_.laser);
  const Pose2 mounting = LaserMounting(scan, options_.laser);
  const OdometryIncrement increment =
      ComputeOdometryIncrement(gate_.last_processed_odometry(), odometry, cpm);

  detail_ = IterationDetail{};
  detail_.iteration = iteration_;
  GenerateProposals(options_, iteration_, poses_, children_, increment, detail_.proposal_poses,
                    detail_.proposal_parents);
  const std::size_t n = detail_.proposal_poses.size();

  // Laser origins in cells, per proposal (extended when recovery proposals are added).
  std::vector<Pose2> lasers;
  auto add_lasers = [&] {
    for (std::size_t i = lasers.size(); i < detail_.proposal_poses.size(); ++i) {
      const Pose2 laser = LaserPose(detail_.proposal_poses[i], mounting);
      lasers.push_back({laser.x * cpm, laser.y * cpm, laser.theta});
    }
  };
  add_lasers();
  const AncestryMap& map = *map_;
  // World beam directions per (proposal, beam), computed on first use and reused by the later
  // (full) pass of the same beam; cheap max-range beams need none. Slot (i, b) is only touched
  // by the task scoring proposal i, so the lazy fill is race-free.
  const std::size_t num_beams = beams.size();
  struct Direction {
    double c = 0.0;
    double s = 0.0;
    bool set = false;
  };
  std::vector<Direction> directions(n * num_beams);
  auto score = [&](std::size_t i, std::size_t b, bool cheap) {
    const Beam& beam = beams[b];
    if (cheap && beam.max_range) return 1.0;  // CheapBeamScore's value for max-range beams
    const std::size_t particle = detail_.proposal_parents[i];
    const auto lookup = [&map, particle](int cx, int cy) { return map.View(particle, cx, cy); };
    Direction& d = directions[i * num_beams + b];
    if (!d.set) {
      const double angle = lasers[i].theta + beam.angle_rad;
      d.c = std::cos(angle);
      d.s = std::sin(angle);
      d.set = true;
    }
    return cheap ? CheapBeamScore(lookup, model_, lasers[i].x, lasers[i].y, d.c, d.s, beam)
                 : FullBeamLikelihood(lookup, model_, lasers[i].x, lasers[i].y, d.c, d.s, beam);
  };
  auto for_each = [this](std::size_t count, const auto& body) { ParallelFor(count, body); };
  CullingStats culling =
      CullProposals(n, beams.size(), filter.culling_passes, filter.cull_threshold,
                    filter.cheap_passes, score, for_each, detail_.log_weights);
  if (collapse_.Collapsed(*std::max_element(detail_.log_weights.begin(),
                                            detail_.log_weights.end()))) {
    // The scan match collapsed (a bump?): also score wide proposals (FilterOptions).
    detail_.recovery_proposals =
        AppendRecoveryProposals(options_, iteration_, poses_, children_, increment,
                                detail_.proposal_poses, detail_.proposal_parents);
    add_lasers();
    directions.resize(detail_.proposal_poses.size() * num_beams);
    const auto score_recovery = [&](std::size_t i, std::size_t b, bool cheap) {
      return score(n + i, b, cheap);
    };
    std::vector<double> recovery_weights;
    const CullingStats more = CullProposals(
        detail_.recovery_proposals, beams.size(), filter.culling_passes, filter.cull_threshold,
        filter.cheap_passes, score_recovery, for_each, recovery_weights);
    detail_.log_weights.insert(detail_.log_weights.end(), recovery_weights.begin(),
                               recovery_weights.end());
    culling.after_cheap += more.after_cheap;
    culling.after_full += more.after_full;
  }
  detail_.after_cheap = culling.after_cheap;
  detail_.after_full = culling.after_full;

  std::size_t best = 0;
  const std::vector<double> weights = RelativeWeights(detail_.log_weights, best);
  collapse_.Record(detail_.log_weights[best]);
  Random rng = Random::Stream(filter.seed, iteration_, StreamPurpose::kResample, 0);
  const ResampleResult resampled = Resample(weights, filter.Samples(), filter.particles, rng);
  detail_.kept = resampled.kept;
  detail_.children = resampled.children;

  // Ancestry tree update (paper sections 3.4-3.5): delete lineages without survivors, merge
  // only children, then add the new particles (a parent with one survivor is reused in place,
  // which is the merge of that survivor into it).
  std::vector<std::size_t> survivors(poses_.size(), 0);
  for (std::size_t k : resampled.kept) ++survivors[detail_.proposal_parents[k]];
  for (std::size_t q = 0; q < leaves_.size(); ++q) {
    if (survivors[q] == 0) map_->DeleteLineage(leaves_[q]);
  }
  map_->MergeOnlyChildren(leaves_);
  std::vector<AncestryMap::NodeId> new_leaves;
  std::vector<Pose2> new_poses;
  new_leaves.reserve(resampled.kept.size());
  best_particle_ = 0;
  for (std::size_t j = 0; j < resampled.kept.size(); ++j) {
    const std::size_t k = resampled.kept[j];
    const std::size_t q = detail_.proposal_parents[k];
    const AncestryMap::NodeId node =
        survivors[q] == 1 ? leaves_[q] : map_->AddChild(leaves_[q]);
    map_->AppendPose(node, detail_.proposal_poses[k]);
    new_leaves.push_back(node);
    new_poses.push_back(detail_.proposal_poses[k]);
    if (detail_.log_weights[k] > detail_.log_weights[resampled.kept[best_particle_]]) {
      best_particle_ = j;
    }
  }
  leaves_ = std::move(new_leaves);
  poses_ = std::move(new_poses);
  children_ = resampled.children;
  map_->BeginEpoch(leaves_);
  AddScansToMap(beams, mounting);

  stats.proposals = detail_.proposal_poses.size();
  stats.recovery_proposals = detail_.recovery_proposals;
  stats.after_cheap = culling.after_cheap;
  stats.after_full = culling.after_full;
  stats.best_log_weight = detail_.log_weights[best];
}

void DpSlam::AddScansToMap(const std::vector<Beam>& beams, const Pose2& mounting) {
  const double cpm = options_.laser.cells_per_m;
  for (std::size_t p = 0; p < leaves_.size(); ++p) {
    const Pose2 laser = LaserPose(poses_[p], mounting);
    for (const Beam& beam : beams) {
      const double angle = laser.theta + beam.angle_rad;
      TraceBeamUpdate(model_, laser.x * cpm, laser.y * cpm, std::cos(angle), std::sin(angle),
                      beam, [&](int cx, int cy, double chord, bool hit) {
                        map_->Observe(p, cx, cy, chord, hit);
                      });
    }
  }
}

std::vector<Pose2> DpSlam::EstimatedPoses() const {
  if (leaves_.empty()) return {};
  return book_.Resolve(map_->Path(leaves_[best_particle_]));
}

OccupancyImage DpSlam::BestMap() const {
  const double cpm = options_.laser.cells_per_m;
  const double prior = options_.laser.prior_distance_cells;
  if (leaves_.empty()) return OccupancyFromCells([](auto&&) {}, cpm, prior);
  const AncestryMap::NodeId leaf = leaves_[best_particle_];
  return OccupancyFromCells([&](auto&& f) { map_->ForEachCellOfLineage(leaf, f); }, cpm, prior);
}

}  // namespace dpslam
