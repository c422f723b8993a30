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
  std::optional<std::size_t> high_particles;
  std::optional<std::size_t> high_samples;
  bool flat = false;

  // Registers --particles, --samples, --threads, --max-scans, --flat, --high-particles,
  // --high-samples and, when `seed_option` is given,
  // the filter's seed under that name (`run` keeps --seed for the simulation).
  void AddTo(CLI::App& command, const char* seed_option) {
    command.add_option("--particles", particles, "kept particles P (overrides the config)");
    command.add_option("--samples", samples, "proposals per iteration S (0 = 10 P)");
    command.add_option("--threads", threads, "threads (0 = all cores; results do not depend on it)");
    command.add_option("--max-scans", max_scans, "map only the first K scans");
    command.add_flag("--flat", flat,
                     "flat DP-SLAM only (the config's filter: {mode: ...} otherwise)");
    command.add_option("--high-particles", high_particles,
                       "kept particles of the levels above the scan level (hierarchy.particles)");
    command.add_option("--high-samples", high_samples,
                       "proposals per step above the scan level (0 = 10 x high particles)");
    if (seed_option != nullptr) command.add_option(seed_option, seed, "the filter's random seed");
  }

  // Writes the given overrides into `slam` (validation is the map job's).
  void ApplyTo(SlamOptions& slam) const {
    if (particles) slam.filter.particles = *particles;
    if (samples) slam.filter.samples = *samples;
    if (threads) slam.filter.threads = *threads;
    if (seed) slam.filter.seed = *seed;
    if (flat) slam.filter.mode = FilterMode::kFlat;
    if (high_particles) slam.hierarchy.particles = *high_particles;
    if (high_samples) slam.hierarchy.samples = *high_samples;
  }
};

}  // namespace dpslam::cli
