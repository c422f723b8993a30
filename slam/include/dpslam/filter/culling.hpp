#pragma once
// Particle culling (paper section 7; DESIGN.md section 5): the beams are split into k
// interleaved subsets (beam j is in subset j mod k) and proposals are scored in k passes; after
// each pass every proposal more than `threshold` log units below the best is dropped. The cheap
// window score runs its k passes first; the survivors are then reset and scored with the full
// likelihood in k passes, with the same culling.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace dpslam {

struct CullingStats {
  std::size_t proposals = 0;
  std::size_t after_cheap = 0;  // survivors of the cheap passes (= proposals without them)
  std::size_t after_full = 0;   // survivors of the full passes
};

// Scores `num_proposals` proposals over `num_beams` beams. `score(i, beam, cheap)` returns the
// (floored, positive) likelihood of one beam for proposal i; `for_each(n, body)` runs body(i)
// for i in [0, n), possibly in parallel (each i writes only its own slot). On return
// `log_weights[i]` is the sum of log full scores, or -infinity for a culled proposal. The result
// does not depend on how for_each schedules the work.
template <class Score, class ForEach>
CullingStats CullProposals(std::size_t num_proposals, std::size_t num_beams, std::size_t passes,
                           double threshold, bool cheap_passes, Score&& score,
                           ForEach&& for_each, std::vector<double>& log_weights) {
  constexpr double kCulled = -std::numeric_limits<double>::infinity();
  CullingStats stats;
  stats.proposals = num_proposals;
  log_weights.assign(num_proposals, 0.0);
  if (passes == 0) passes = 1;

  auto run_passes = [&](bool cheap) {
    for (std::size_t pass = 0; pass < passes; ++pass) {
      for_each(num_proposals, [&](std::size_t i) {
        if (log_weights[i] == kCulled) return;
        double sum = log_weights[i];
        for (std::size_t beam = pass; beam < num_beams; beam += passes) {
          sum += std::log(score(i, beam, cheap));
        }
        log_weights[i] = sum;
      });
      double best = kCulled;
      for (double w : log_weights) best = w > best ? w : best;
      for (double& w : log_weights) {
        if (w < best - threshold) w = kCulled;
      }
    }
  };
  auto count_alive = [&] {
    std::size_t n = 0;
    for (double w : log_weights) n += w != kCulled ? 1 : 0;
    return n;
  };

  if (cheap_passes) {
    run_passes(true);
    stats.after_cheap = count_alive();
    for (double& w : log_weights) {
      if (w != kCulled) w = 0.0;  // the cheap score is a filter only, not part of the weight
    }
  } else {
    stats.after_cheap = num_proposals;
  }
  run_passes(false);
  stats.after_full = count_alive();
  return stats;
}

}  // namespace dpslam
