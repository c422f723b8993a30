#pragma once
// The filter options that `dpslam map` and `dpslam run` take on the command line, over the
// options of the config file or the scenario's `slam:` block.

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "dpslam/filter/slam_options.hpp"

namespace dpslam::cli {

struct FilterOverrides {
  std::optional<std::size_t> particles;
  std::optional<std::size_t> samples;
  std::optional<std::size_t> threads;
  std::optional<std::uint64_t> seed;  // the filter's seed
  std::optional<std::size_t> max_scans;

  // Registers --particles, --samples, --threads, --max-scans and, when `seed_option` is given,
  // the filter's seed under that name (`run` keeps --seed for the simulation).
  void AddTo(CLI::App& command, const char* seed_option) {
    command.add_option("--particles", particles, "kept particles P (overrides the config)");
    command.add_option("--samples", samples, "proposals per iteration S (0 = 10 P)");
    command.add_option("--threads", threads, "threads (0 = all cores; results do not depend on it)");
    command.add_option("--max-scans", max_scans, "map only the first K scans");
    if (seed_option != nullptr) command.add_option(seed_option, seed, "the filter's random seed");
  }

  // Writes the given overrides into `filter` (validation is the map job's).
  void ApplyTo(FilterOptions& filter) const {
    if (particles) filter.particles = *particles;
    if (samples) filter.samples = *samples;
    if (threads) filter.threads = *threads;
    if (seed) filter.seed = *seed;
  }
};

}  // namespace dpslam::cli
