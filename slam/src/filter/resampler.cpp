#include "dpslam/filter/resampler.hpp"

#include <stdexcept>

namespace dpslam {

std::vector<std::size_t> SystematicDraws(std::span<const double> weights, std::size_t num_draws,
                                         Random& rng) {
  double total = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    total += weights[i];
    if (weights[i] > 0.0) last_positive = i;
  }
  std::vector<std::size_t> draws;
  draws.reserve(num_draws);
  const double step = total / static_cast<double>(num_draws);
  double position = rng.Uniform01() * step;
  double cumulative = 0.0;
  std::size_t i = 0;
  for (std::size_t k = 0; k < num_draws; ++k) {
    while (i < last_positive && (weights[i] <= 0.0 || position >= cumulative + weights[i])) {
      cumulative += weights[i];
      ++i;
    }
    draws.push_back(i);
    position += step;
  }
  return draws;
}

ResampleResult Resample(std::span<const double> weights, std::size_t num_draws,
                        std::size_t max_distinct, Random& rng) {
  if (num_draws == 0 || max_distinct == 0) {
    throw std::invalid_argument("Resample: num_draws and max_distinct must be positive");
  }
  double total = 0.0;
  for (double w : weights) {
    if (!(w >= 0.0)) throw std::invalid_argument("Resample: weights must be non-negative");
    total += w;
  }
  if (!(total > 0.0)) throw std::invalid_argument("Resample: weights must not all be zero");

  std::vector<std::size_t> draws = SystematicDraws(weights, num_draws, rng);
  std::vector<std::size_t> counts(weights.size(), 0);
  std::size_t distinct = 0;
  for (std::size_t d : draws) distinct += counts[d]++ == 0 ? 1 : 0;

  if (distinct > max_distinct) {
    // Step 3: draws in random order until max_distinct are chosen.
    for (std::size_t k = draws.size(); k > 1; --k) {
      const std::size_t j = rng.UniformIndex(k);
      std::swap(draws[k - 1], draws[j]);
    }
    std::fill(counts.begin(), counts.end(), 0);
    std::size_t chosen = 0;
    std::size_t used = 0;
    for (std::size_t d : draws) {
      ++used;
      if (counts[d]++ == 0 && ++chosen == max_distinct) break;
    }
    const std::size_t remaining = num_draws - used;
    if (remaining > 0) {
      std::vector<std::size_t> chosen_index;
      std::vector<double> chosen_weight;
      for (std::size_t i = 0; i < counts.size(); ++i) {
        if (counts[i] > 0) {
          chosen_index.push_back(i);
          chosen_weight.push_back(weights[i]);
        }
      }
      for (std::size_t d : SystematicDraws(chosen_weight, remaining, rng)) {
        ++counts[chosen_index[d]];
      }
    }
  }

  ResampleResult result;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] > 0) {
      result.kept.push_back(i);
      result.draws.push_back(counts[i]);
    }
  }
  return result;
}

}  // namespace dpslam
