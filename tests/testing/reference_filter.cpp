#include "testing/reference_filter.hpp"

#include <algorithm>
#include <cmath>

#include "dpslam/filter/culling.hpp"
#include "dpslam/filter/resampler.hpp"

namespace dpslam::testing {

ReferenceFilter::ReferenceFilter(const SlamOptions& options)
    : options_((options.Validate(), options)),
      model_(options.laser),
      gate_(options.filter),
      collapse_(options.filter) {}

void ReferenceFilter::AddScan(Particle& particle, const std::vector<Beam>& beams,
                              const Pose2& mounting) {
  const double cpm = options_.laser.cells_per_m;
  const Pose2 laser = LaserPose(particle.pose, mounting);
  for (const Beam& beam : beams) {
    const double angle = laser.theta + beam.angle_rad;
    TraceBeamUpdate(model_, laser.x * cpm, laser.y * cpm, std::cos(angle), std::sin(angle), beam,
                    [&](int cx, int cy, double chord, bool hit) {
                      const std::uint64_t key = CellKey(cx, cy);
                      touched_.insert(key);
                      auto it = particle.map.find(key);
                      if (it == particle.map.end()) {
                        it = particle.map
                                 .emplace(key, StartingStats(nullptr, model_.prior_distance_cells))
                                 .first;
                      }
                      AddObservation(it->second, chord, hit);
                    });
  }
}

bool ReferenceFilter::ProcessScan(const LaserScan& scan) {
  const Pose2 odometry = gate_.OdometryOf(scan);
  if (!gate_.ShouldProcess(scan)) {
    book_.Add(iteration_, Between(gate_.last_processed_odometry(), odometry));
    gate_.MarkSeen(scan);
    return false;
  }
  touched_.clear();
  const std::vector<Beam> beams = PrepareBeams(scan, options_.laser);
  const Pose2 mounting = LaserMounting(scan, options_.laser);
  if (!gate_.started()) {
    particles_.assign(1, Particle{odometry, {}, {odometry}});
    children_ = {options_.filter.Samples()};
    best_particle_ = 0;
    detail_ = IterationDetail{};
    detail_.kept = {0};
    detail_.children = children_;
    AddScan(particles_[0], beams, mounting);
  } else {
    ++iteration_;
    const FilterOptions& filter = options_.filter;
    const double cpm = options_.laser.cells_per_m;
    const OdometryIncrement increment =
        ComputeOdometryIncrement(gate_.last_processed_odometry(), odometry, cpm);
    std::vector<Pose2> parent_poses;
    for (const Particle& p : particles_) parent_poses.push_back(p.pose);
    detail_ = IterationDetail{};
    detail_.iteration = iteration_;
    GenerateProposals(options_, iteration_, parent_poses, children_, increment,
                      detail_.proposal_poses, detail_.proposal_parents);
    const std::size_t n = detail_.proposal_poses.size();
    auto score = [&](std::size_t i, std::size_t b, bool cheap) {
      const CellMap& map = particles_[detail_.proposal_parents[i]].map;
      const auto lookup = [&](int cx, int cy) -> const CellStats* {
        const std::uint64_t key = CellKey(cx, cy);
        touched_.insert(key);
        const auto it = map.find(key);
        return it == map.end() ? nullptr : &it->second;
      };
      const Pose2 laser = LaserPose(detail_.proposal_poses[i], mounting);
      const double angle = laser.theta + beams[b].angle_rad;
      const double c = std::cos(angle);
      const double s = std::sin(angle);
      const double x0 = laser.x * cpm;
      const double y0 = laser.y * cpm;
      return cheap ? CheapBeamScore(lookup, model_, x0, y0, c, s, beams[b])
                   : FullBeamLikelihood(lookup, model_, x0, y0, c, s, beams[b]);
    };
    auto serial = [](std::size_t count, const auto& body) {
      for (std::size_t i = 0; i < count; ++i) body(i);
    };
    CullingStats culling =
        CullProposals(n, beams.size(), filter.culling_passes, filter.cull_threshold,
                      filter.cheap_passes, score, serial, detail_.log_weights);
    if (collapse_.Collapsed(*std::max_element(detail_.log_weights.begin(),
                                              detail_.log_weights.end()))) {
      detail_.recovery_proposals =
          AppendRecoveryProposals(options_, iteration_, parent_poses, children_, increment,
                                  detail_.proposal_poses, detail_.proposal_parents);
      const auto score_recovery = [&](std::size_t i, std::size_t b, bool cheap) {
        return score(n + i, b, cheap);
      };
      std::vector<double> recovery_weights;
      const CullingStats more = CullProposals(
          detail_.recovery_proposals, beams.size(), filter.culling_passes,
          filter.cull_threshold, filter.cheap_passes, score_recovery, serial, recovery_weights);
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

    std::vector<Particle> next;
    best_particle_ = 0;
    for (std::size_t j = 0; j < resampled.kept.size(); ++j) {
      const std::size_t k = resampled.kept[j];
      Particle child = particles_[detail_.proposal_parents[k]];  // the map copy
      child.pose = detail_.proposal_poses[k];
      child.path.push_back(child.pose);
      next.push_back(std::move(child));
      if (detail_.log_weights[k] > detail_.log_weights[resampled.kept[best_particle_]]) {
        best_particle_ = j;
      }
    }
    particles_ = std::move(next);
    children_ = resampled.children;
    for (Particle& p : particles_) AddScan(p, beams, mounting);
  }
  gate_.MarkProcessed(scan);
  gate_.MarkSeen(scan);
  book_.Add(iteration_, Pose2{});
  return true;
}

std::vector<Pose2> ReferenceFilter::EstimatedPoses() const {
  if (particles_.empty()) return {};
  return book_.Resolve(particles_[best_particle_].path);
}

}  // namespace dpslam::testing
