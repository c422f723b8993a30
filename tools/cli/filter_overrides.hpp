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

  // The most threads a command line may ask for.
  static constexpr std::uint64_t kMaxThreads = 1024;

  // Registers --particles, --samples, --threads, --filter-seed and --max-scans; `source` names
  // where the defaults come from ("the config", "the scenario's slam: block").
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
  }

  // Writes the given overrides into `filter`.
  void ApplyTo(FilterOptions& filter) const {
    if (particles) filter.particles = *particles;
    if (samples) filter.samples = *samples;
    if (threads) filter.threads = *threads;
    if (seed) filter.seed = *seed;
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
          {"particles", particles}, {"samples", samples}, {"threads", threads}};
      for (const auto& [key, value] : given) {
        if (value && what.rfind(std::string("filter.") + key + ":", 0) == 0) {
          return fmt::format("--{} {}: {}", key, *value, what);
        }
      }
    }
    return {};
  }
};

}  // namespace dpslam::cli
