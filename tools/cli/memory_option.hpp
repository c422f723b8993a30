#pragma once
// `--max-memory SIZE` (map, run, simulate): the memory budget that grids, images, worlds and the
// filter's particles are checked against before they are allocated (dpslam/memory_budget.hpp).

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "cli/command_line.hpp"
#include "dpslam/memory_budget.hpp"

namespace dpslam::cli {

// "4G", "512M", "1.5GiB", "64k", "100000000" (bytes); K, M, G, T are powers of 1024. nullopt
// for anything else and for sizes outside [1 MiB, 1 TiB].
inline std::optional<std::uint64_t> ParseByteSize(const std::string& text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit = text.substr(used);
  for (const char* suffix : {"iB", "B"}) {
    const std::string s(suffix);
    if (unit.size() >= s.size() && unit.compare(unit.size() - s.size(), s.size(), s) == 0) {
      unit.erase(unit.size() - s.size());
      break;
    }
  }
  double scale = 1.0;
  if (unit == "k" || unit == "K") {
    scale = 1024.0;
  } else if (unit == "m" || unit == "M") {
    scale = 1024.0 * 1024.0;
  } else if (unit == "g" || unit == "G") {
    scale = 1024.0 * 1024.0 * 1024.0;
  } else if (unit == "t" || unit == "T") {
    scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  } else if (!unit.empty()) {
    return std::nullopt;
  }
  const double bytes = value * scale;
  if (!std::isfinite(bytes) || bytes < 1024.0 * 1024.0 ||
      bytes > 1024.0 * 1024.0 * 1024.0 * 1024.0) {
    return std::nullopt;
  }
  return static_cast<std::uint64_t>(bytes);
}

struct MemoryOption {
  std::string text;

  void AddTo(CLI::App& command) {
    command
        .add_option("--max-memory", text,
                    WithDefault("memory budget for grids, images, worlds and the filter's "
                                "particles, e.g. 2G or 512M",
                                "4G, or 3/4 of ulimit -v when lower"))
        ->type_name("SIZE")
        ->check([](const std::string& value) {
          return ParseByteSize(value) ? std::string()
                                      : "expected a size in [1M, 1T] such as 2G or 512M";
        });
  }
  std::uint64_t Bytes() const {
    return text.empty() ? DefaultMemoryBudget() : *ParseByteSize(text);
  }
};

}  // namespace dpslam::cli
