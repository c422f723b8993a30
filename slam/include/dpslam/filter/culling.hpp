#pragma once
// Particle culling (paper section 7; DESIGN.md section 5): proposals are scored in passes, each
// over a subset of the step's beams, and after each pass every proposal more than `threshold`
// log units below the best is dropped. The scan level splits one scan's beams into k interleaved
// subsets (beam j in subset j mod k) and first runs its passes with the cheap window score,
// which only filters: the survivors are reset and scored again with the full likelihood. A level
// of the hierarchy scores a segment one scan per pass, full score only.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace dpslam {

// One beam of a step's observation: scan `scan` of the step, beam `beam` of that scan.
struct BeamRef {
  std::uint32_t scan = 0;
  std::uint32_t beam = 0;
};

// The order in which a step's beams are scored, and where culling happens.
struct CullingPlan {
  // Run all passes with the cheap window score first, then reset the survivors' weights and run
  // them again with the full score (the released code's QuickScore prepass).
  bool cheap_first = false;
  // Culling follows each pass; a beam appears in exactly one pass.
  std::vector<std::vector<BeamRef>> passes;

  // One scan of `num_beams` beams in `subsets` interleaved passes (subset p holds beams p,
  // p + subsets, ...); passes without beams are left out.
  static CullingPlan Interleaved(std::size_t num_beams, std::size_t subsets, bool cheap_first);
  // A segment: pass s holds every beam of scan s, in order.
  static CullingPlan PerScan(const std::vector<std::size_t>& beams_per_scan);
};

struct CullingStats {
  std::size_t proposals = 0;
  std::size_t after_cheap = 0;  // survivors of the cheap passes (= proposals without them)
  std::size_t after_full = 0;   // survivors of the full passes
};

// Drops every weight more than `threshold` below the best of `log_weights` (a weight exactly
// `threshold` below survives) and returns how many are left.
inline std::size_t CullBelowBest(std::vector<double>& log_weights, double threshold) {
  constexpr double kCulled = -std::numeric_limits<double>::infinity();
  double best = kCulled;
  for (double w : log_weights) best = w > best ? w : best;
  std::size_t alive = 0;
  for (double& w : log_weights) {
    if (w < best - threshold) w = kCulled;
    alive += w != kCulled ? 1 : 0;
  }
  return alive;
}

// Proposals scored together, beam by beam (CullProposals).
inline constexpr std::size_t kProposalBlock = 8;

// A beam score that carries no evidence (penetration_model.hpp, BeamModel::unseen_is_unknown).
inline constexpr double kNoEvidence = -1.0;

// CullProposals' has_reading when nothing is imputed.
struct EveryBeamHasAReading {
  bool operator()(BeamRef) const { return true; }
};

// Scores `num_proposals` proposals by `plan`. `score(i, BeamRef, cheap)` returns the (floored,
// positive) likelihood of one beam for proposal i; `for_each(n, body)` runs body(b) for b in
// [0, n), possibly in parallel (each b writes only its own slots). On return `log_weights[i]` is
// the sum of the logs of proposal i's full scores in plan order, or -infinity for a culled
// proposal. The result does not depend on how for_each schedules the work.
//
// With `impute_no_evidence`, score may also return kNoEvidence for a beam with a reading: such
// a beam adds the mean log score of the beams with readings of the same pass that did score,
// for the same proposal (nothing if none did), after them; `has_reading(BeamRef)` says which
// beams have one (no-return beams, which score about 1 through free ground, would raise the
// mean). So the weight does not depend on how many of a scan's readings fall on ground the map
// has not seen, only on how well the others fit: a constant for those beams, 0 or the floor,
// would favour the poses that put more of them there, or fewer.
//
// Within a pass, a block of kProposalBlock consecutive proposals is scored one beam at a time
// across the block (each proposal's sum still adds its beams in plan order, so the sums are the
// same as proposal by proposal). Consecutive proposals mostly share a parent (the engine draws a
// particle's proposals one after the other) and differ by a little motion noise, so one beam's
// rays of a block cross nearly the same cells one after another and find their rows and entries
// in the processor's cache (BENCHMARKS.md, "Scoring a block of proposals beam by beam").
template <class Score, class ForEach, class HasReading = EveryBeamHasAReading>
CullingStats CullProposals(std::size_t num_proposals, const CullingPlan& plan, double threshold,
                           Score&& score, ForEach&& for_each, std::vector<double>& log_weights,
                           bool impute_no_evidence = false, HasReading&& has_reading = {}) {
  constexpr double kCulled = -std::numeric_limits<double>::infinity();
  CullingStats stats;
  stats.proposals = num_proposals;
  log_weights.assign(num_proposals, 0.0);
  std::size_t alive = num_proposals;

  auto run_passes = [&](bool cheap) {
    for (const std::vector<BeamRef>& pass : plan.passes) {
      const std::size_t blocks = (num_proposals + kProposalBlock - 1) / kProposalBlock;
      for_each(blocks, [&](std::size_t block) {
        const std::size_t begin = block * kProposalBlock;
        const std::size_t end = std::min(begin + kProposalBlock, num_proposals);
        std::size_t live[kProposalBlock];
        double sums[kProposalBlock];
        std::size_t n = 0;
        for (std::size_t i = begin; i < end; ++i) {
          if (log_weights[i] == kCulled) continue;
          live[n] = i;
          sums[n++] = log_weights[i];
        }
        if (!impute_no_evidence) {
          for (const BeamRef& beam : pass) {
            for (std::size_t k = 0; k < n; ++k) sums[k] += std::log(score(live[k], beam, cheap));
          }
        } else {
          double pass_sums[kProposalBlock] = {};
          double reading_sums[kProposalBlock] = {};
          std::size_t readings[kProposalBlock] = {};
          std::size_t missing[kProposalBlock] = {};
          for (const BeamRef& beam : pass) {
            const bool reading = has_reading(beam);
            for (std::size_t k = 0; k < n; ++k) {
              const double value = score(live[k], beam, cheap);
              if (value == kNoEvidence) {
                ++missing[k];
                continue;
              }
              const double log_value = std::log(value);
              pass_sums[k] += log_value;
              if (reading) {
                reading_sums[k] += log_value;
                ++readings[k];
              }
            }
          }
          for (std::size_t k = 0; k < n; ++k) {
            const double mean =
                readings[k] == 0 ? 0.0 : reading_sums[k] / static_cast<double>(readings[k]);
            sums[k] += pass_sums[k] + mean * static_cast<double>(missing[k]);
          }
        }
        for (std::size_t k = 0; k < n; ++k) log_weights[live[k]] = sums[k];
      });
      alive = CullBelowBest(log_weights, threshold);
    }
  };

  if (plan.cheap_first) {
    run_passes(true);
    stats.after_cheap = alive;
    for (double& w : log_weights) {
      if (w != kCulled) w = 0.0;  // the cheap score is a filter only, not part of the weight
    }
  } else {
    stats.after_cheap = num_proposals;
  }
  run_passes(false);
  stats.after_full = alive;
  return stats;
}

}  // namespace dpslam
