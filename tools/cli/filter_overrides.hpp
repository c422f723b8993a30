#pragma once
// The filter options that `dpslam map` and `dpslam run` take on the command line, over the
// options of the config file or the scenario's `slam:` block.

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "cli/command_line.hpp"
#include "dpslam/filter/slam_options.hpp"

namespace dpslam::cli {

struct FilterOverrides {
  std::optional<std::size_t> particles;
  std::optional<std::size_t> samples;
  std::optional<std::size_t> threads;
  std::optional<std::uint64_t> seed;  // the filter's seed (--filter-seed)
  std::optional<std::size_t> max_scans;
  std::optional<std::size_t> high_particles;
  std::optional<std::size_t> high_samples;
  bool flat = false;
  bool hierarchical = false;

  // The most threads a command line may ask for.
  static constexpr std::uint64_t kMaxThreads = 1024;

  // Registers --particles, --samples, --threads, --filter-seed, --max-scans, --flat,
  // --hierarchical, --high-particles and --high-samples; `source` names where the defaults come
  // from ("the config", "the scenario's slam: block").
  void AddTo(CLI::App& command, const std::string& source) {
    const FilterOptions defaults;
    const auto from = [&source](const char* key, const std::string& value) {
      return fmt::format("{}'s filter.{}, else {}", source, key, value);
    };
    command
        .add_option(
            "--particles", particles,
            WithDefault("kept particles P", from("particles", std::to_string(defaults.particles))))
        ->type_name("P")
        ->check(CountIn(1, UINT64_MAX));
    command
        .add_option("--samples", samples,
                    WithDefault("proposals per iteration S, 0 = 10 P", from("samples", "0")))
        ->type_name("S")
        ->check(CountIn(0, UINT64_MAX));
    command
        .add_option("--threads", threads,
                    WithDefault("threads, 0 = all cores; results do not depend on it",
                                from("threads", "0")))
        ->type_name("T")
        ->check(CountIn(0, kMaxThreads));
    AddFilterSeed(command, seed, from("seed", std::to_string(defaults.seed)));
    command.add_option("--max-scans", max_scans, WithDefault("map only the first K scans", "all"))
        ->type_name("K")
        ->check(CountIn(1, UINT64_MAX));
    auto* flat_flag = command.add_flag(
        "--flat", flat,
        fmt::format("the flat filter alone (the default, unless {}'s filter.mode says "
                    "hierarchical)",
                    source));
    command
        .add_flag("--hierarchical", hierarchical,
                  fmt::format("hierarchical DP-SLAM (paper section 5; else {}'s filter.mode, "
                              "else flat)",
                              source))
        ->excludes(flat_flag);
    const HierarchyOptions high;
    command
        .add_option(
            "--high-particles", high_particles,
            WithDefault("kept particles of each level above the scan level",
                        fmt::format("{}'s hierarchy.particles, else {}", source, high.particles)))
        ->type_name("P")
        ->check(CountIn(1, UINT64_MAX));
    command
        .add_option("--high-samples", high_samples,
                    WithDefault("proposals per step above the scan level, 0 = 10 x high P",
                                fmt::format("{}'s hierarchy.samples, else 0", source)))
        ->type_name("S")
        ->check(CountIn(0, UINT64_MAX));
  }

  // Writes the given overrides into `slam`.
  void ApplyTo(SlamOptions& slam) const {
    if (particles) slam.filter.particles = *particles;
    if (samples) slam.filter.samples = *samples;
    if (threads) slam.filter.threads = *threads;
    if (seed) slam.filter.seed = *seed;
    if (flat) slam.filter.mode = FilterMode::kFlat;
    if (hierarchical) slam.filter.mode = FilterMode::kHierarchical;
    if (high_particles) slam.hierarchy.particles = *high_particles;
    if (high_samples) slam.hierarchy.samples = *high_samples;
  }

  // Empty when `resolved` (the options with the overrides applied) is valid or its fault is
  // not an override's; else the usage error, naming the option ("--samples 10: filter.samples:
  // must be 0 ...").
  std::string UsageProblem(const SlamOptions& resolved) const {
    try {
      resolved.Validate();
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      const std::pair<const char*, std::optional<std::size_t>> given[] = {
          {"filter.particles", particles},
          {"filter.samples", samples},
          {"filter.threads", threads},
          {"hierarchy.particles", high_particles},
          {"hierarchy.samples", high_samples}};
      const char* flags[] = {"--particles", "--samples", "--threads", "--high-particles",
                             "--high-samples"};
      for (std::size_t i = 0; i < std::size(given); ++i) {
        const auto& [key, value] = given[i];
        if (value && what.rfind(std::string(key) + ":", 0) == 0) {
          return fmt::format("{} {}: {}", flags[i], *value, what);
        }
      }
    }
    return {};
  }
};

}  // namespace dpslam::cli
