// ms per iteration of the flat DP-SLAM filter against P (S = 10 P) on a fixed log: the first
// scans of loop5 (DESIGN.md section 7). Run:
//   build/release/bin/dpslam_filter_bench [--scans=N] [--benchmark_filter=...]
// Each benchmark iteration maps the first N scans (default 60) from scratch; the reported
// counter ms_per_scan is wall milliseconds per processed scan.

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "dpslam/io/log_io.hpp"
#include "dpslam/filter/flat_filter.hpp"

namespace {

std::size_t g_scans = 60;

const std::vector<dpslam::LaserScan>& Loop5Scans() {
  static const std::vector<dpslam::LaserScan> kScans = [] {
    std::vector<dpslam::LaserScan> scans;
    auto reader = dpslam::OpenLog(std::filesystem::path(DPSLAM_SHARED_DATA_DIR) / "dpslam" /
                                  "loop5.log");
    while (scans.size() < g_scans) {
      auto scan = dpslam::NextScan(*reader);
      if (!scan) break;
      scans.push_back(std::move(*scan));
    }
    return scans;
  }();
  return kScans;
}

void BM_FlatFilter(benchmark::State& state) {
  const auto& scans = Loop5Scans();
  dpslam::SlamOptions options;
  options.filter.particles = static_cast<std::size_t>(state.range(0));
  options.filter.samples = 0;  // 10 P
  options.filter.threads = static_cast<std::size_t>(state.range(1));
  double total_ms = 0.0;
  std::size_t processed = 0;
  std::size_t entries = 0;
  for (auto _ : state) {
    dpslam::FlatFilter filter(options);
    for (const auto& scan : scans) filter.ProcessScan(scan);
    for (const auto& s : filter.Statistics()) total_ms += s.ms;
    processed += filter.Statistics().size();
    entries = filter.Map().EntryCount();
  }
  state.counters["ms_per_scan"] = total_ms / static_cast<double>(processed);
  state.counters["grid_entries"] = static_cast<double>(entries);
}

BENCHMARK(BM_FlatFilter)
    ->ArgNames({"P", "threads"})
    ->Args({10, 0})
    ->Args({30, 0})
    ->Args({50, 0})
    ->Args({100, 0})
    ->Args({200, 0})
    ->Args({50, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace

int main(int argc, char** argv) {
  // Take --scans=N out of argv before Google Benchmark sees it.
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--scans=", 8) == 0) {
      g_scans = std::strtoul(argv[i] + 8, nullptr, 10);
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
