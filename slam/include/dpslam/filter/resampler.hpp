#pragma once
// Linear-time resampling with the cap of P distinct survivors (DESIGN.md section 5,
// "Particles, culling, resampling").
//
// What it does, exactly:
//  1. S systematic draws over the weights (one uniform offset, S equally spaced positions,
//     one pass over the cumulative sum): O(S + N).
//  2. If at most P proposals were drawn, their draw counts are the result.
//  3. Otherwise the draws are put in a random order (Fisher-Yates) and taken one by one until P
//     distinct proposals are chosen, as the released code draws until P distinct; the remaining
//     draws are spread over the chosen proposals by a second systematic pass over their weights.
// The kept proposals are returned in increasing index order with their counts, which become the
// number of proposals each kept particle gets in the next iteration.

#include <cstddef>
#include <span>
#include <vector>

#include "dpslam/random.hpp"

namespace dpslam {

struct ResampleResult {
  std::vector<std::size_t> kept;      // proposal indices, increasing
  std::vector<std::size_t> draws;  // draws per kept proposal, each >= 1, summing to S
};

// `weights` are non-negative and not all zero (need not be normalised); `num_draws` = S > 0,
// `max_distinct` = P > 0. Throws std::invalid_argument otherwise.
ResampleResult Resample(std::span<const double> weights, std::size_t num_draws,
                        std::size_t max_distinct, Random& rng);

// Systematic draws: `num_draws` indices into `weights`, in increasing order.
std::vector<std::size_t> SystematicDraws(std::span<const double> weights, std::size_t num_draws,
                                         Random& rng);

}  // namespace dpslam
