// The constant-time claim lap by lap (issue 12; paper section 3.6: the cost of an iteration does
// not grow with the time spent mapping): maps a lapped scenario with its slam: block (the flat
// filter) and prints, for every lap, the mean wall and CPU milliseconds per iteration, the mean
// proposals scored in full per iteration (those left after the cheap passes), the grid's
// entries, the ancestry nodes, the process's resident and peak memory at the lap's end and where
// the map's memory is (AncestryMap::Memory: the entry pool, of it the live entries, the tiles,
// the nodes' lists, the cache rows), then the ratios the goals name (lap N against lap 2
// in ms per iteration, the peak after lap N against the peak after lap 5). E.g.
//   build/release/bin/dpslam_lap_bench --input=scenarios/loop_25laps.yaml --csv=laps.csv
//       --png=laps.png
// Flags: --input=SCENARIO.yaml (simulated with its seed; default scenarios/loop_5laps.yaml),
// --threads=T (0 = all cores, the default), --csv=FILE, --png=FILE (the table as a plot).
// A lap ends at the first ground-truth pose within 1 m of the route's start after the robot has
// been more than 3 m from it (a rest shorter than half a lap joins the last lap); the scans of a
// lap are those stamped before its end.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "dpslam/filter/flat_filter.hpp"
#include "report/plots.hpp"

namespace {

using dpslam::bench::Num;

double Mib(std::size_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

constexpr double kLapFarM = 3.0;
constexpr double kLapBackM = 1.0;

// The times at which the truth comes back to its start (see the file comment); the last lap
// ends with the log.
std::vector<double> LapEnds(const std::vector<dpslam::StampedPose>& truth) {
  std::vector<double> ends;
  if (truth.empty()) return ends;
  const dpslam::Pose2 start = truth.front().pose;
  bool far = false;
  for (const dpslam::StampedPose& sample : truth) {
    const double d = std::hypot(sample.pose.x - start.x, sample.pose.y - start.y);
    if (d > kLapFarM) far = true;
    if (far && d < kLapBackM) {
      ends.push_back(sample.timestamp_s);
      far = false;
    }
  }
  // The rest after the last return is a lap of its own if it is at least half a lap long;
  // otherwise it belongs to the last lap.
  const double end = truth.back().timestamp_s;
  const double mean_lap =
      ends.empty() ? 0.0
                   : (ends.back() - truth.front().timestamp_s) / static_cast<double>(ends.size());
  if (ends.empty() || end - ends.back() >= 0.5 * mean_lap) {
    ends.push_back(end);
  } else {
    ends.back() = end;
  }
  return ends;
}

struct LapRow {
  std::size_t lap = 0;  // 1-based
  double end_s = 0.0;
  std::size_t iterations = 0;
  double wall_ms = 0.0;  // sum over the lap's iterations
  double scored_in_full = 0.0;  // proposals left after the cheap passes, summed likewise
  double cpu_s = 0.0;    // process CPU during the lap
  std::size_t entries = 0;
  std::size_t nodes = 0;
  double rss_mib = 0.0;
  double peak_mib = 0.0;
  dpslam::AncestryMap::MemoryUse map;
  double ms_per_iteration() const { return iterations ? wall_ms / Count() : 0.0; }
  double cpu_ms_per_iteration() const { return iterations ? 1000.0 * cpu_s / Count() : 0.0; }
  double Count() const { return static_cast<double>(iterations); }
  double full_per_iteration() const { return iterations ? scored_in_full / Count() : 0.0; }
};

void PrintRatio(const char* what, const std::vector<LapRow>& rows, std::size_t lap,
                std::size_t base, double (*value)(const LapRow&)) {
  if (rows.size() < std::max(lap, base)) return;
  const double ratio = value(rows[lap - 1]) / value(rows[base - 1]);
  std::printf("%s: lap %zu / lap %zu = %.3f\n", what, lap, base, ratio);
}

}  // namespace

int main(int argc, char** argv) {
  using dpslam::bench::FlagValue;
  const std::string source =
      FlagValue(argc, argv, "input", std::string(DPSLAM_SOURCE_DIR) + "/scenarios/loop_5laps.yaml");
  const std::size_t threads = std::stoul(FlagValue(argc, argv, "threads", "0"));
  const std::string csv_path = FlagValue(argc, argv, "csv", "");
  const std::string png_path = FlagValue(argc, argv, "png", "");

  const dpslam::bench::BenchInput input = dpslam::bench::LoadBenchInput(source, SIZE_MAX);
  const std::vector<double> ends = LapEnds(input.truth);
  if (ends.empty()) {
    std::fprintf(stderr, "%s: no ground truth to split laps by\n", source.c_str());
    return 2;
  }
  dpslam::SlamOptions options = input.options;
  options.filter.max_memory_bytes = dpslam::bench::BenchMemoryBudget();
  options.filter.threads = threads;
  if (options.filter.mode != dpslam::FilterMode::kFlat) {
    std::fprintf(stderr, "%s: the lap benchmark runs the flat filter (filter: {mode: flat})\n",
                 source.c_str());
    return 2;
  }
  std::printf("input %s, %zu scans, %zu laps, flat, P = %zu, S = %zu, threads %zu\n",
              input.name.c_str(), input.scans.size(), ends.size(), options.filter.particles,
              options.filter.Samples(), threads);
  std::printf("%4s %8s %6s %9s %10s %7s %12s %7s %8s %9s | map MiB: %6s %6s %6s %6s %6s\n",
              "lap", "end s", "iters", "ms/iter", "cpu ms/it", "full/it", "entries", "nodes",
              "RSS MiB", "peak MiB", "pool", "live", "tiles", "nodes", "rows");

  auto filter = std::make_unique<dpslam::FlatFilter>(options);
  std::vector<LapRow> rows;
  LapRow row;
  row.lap = 1;
  double cpu_mark = dpslam::bench::ProcessCpuSeconds();
  auto close_lap = [&](std::size_t lap_index) {
    const auto& stats = filter->Statistics();
    row.end_s = ends[lap_index];
    row.cpu_s = dpslam::bench::ProcessCpuSeconds() - cpu_mark;
    row.entries = stats.empty() ? 0 : stats.back().grid_entries;
    row.nodes = stats.empty() ? 0 : stats.back().ancestry_nodes;
    row.rss_mib = dpslam::bench::ResidentMiB();
    row.map = filter->Map().Memory();
    // VmHWM is refreshed lazily by the kernel and can read below an earlier value: keep the most.
    row.peak_mib = std::max(dpslam::bench::PeakResidentMiB(), rows.empty() ? 0.0 : rows.back().peak_mib);
    std::printf("%4zu %8.1f %6zu %9.2f %10.2f %7.1f %12zu %7zu %8.1f %9.1f |          %6.1f "
                "%6.1f %6.1f %6.1f %6.1f\n",
                row.lap, row.end_s, row.iterations, row.ms_per_iteration(),
                row.cpu_ms_per_iteration(), row.full_per_iteration(), row.entries, row.nodes,
                row.rss_mib, row.peak_mib,
                Mib(row.map.entry_blocks), Mib(row.map.live_entries), Mib(row.map.tiles),
                Mib(row.map.nodes), Mib(row.map.cache_rows));
    std::fflush(stdout);
    rows.push_back(row);
    row = LapRow{};
    row.lap = rows.size() + 1;
    cpu_mark = dpslam::bench::ProcessCpuSeconds();
  };
  std::size_t lap = 0;
  for (const dpslam::LaserScan& scan : input.scans) {
    while (lap + 1 < ends.size() && scan.stamp.ipc_timestamp_s > ends[lap]) close_lap(lap++);
    const auto stats = filter->ProcessScan(scan);
    // The first step only initialises the map: not an iteration of the filter.
    if (stats && stats->iteration > 0) {
      ++row.iterations;
      row.wall_ms += stats->ms;
      row.scored_in_full += static_cast<double>(stats->after_cheap);
    }
  }
  close_lap(lap);

  PrintRatio("ms per iteration", rows, rows.size(), 2, [](const LapRow& r) {
    return r.ms_per_iteration();
  });
  PrintRatio("cpu ms per iteration", rows, rows.size(), 2, [](const LapRow& r) {
    return r.cpu_ms_per_iteration();
  });
  PrintRatio("peak memory", rows, rows.size(), 5, [](const LapRow& r) { return r.peak_mib; });

  dpslam::bench::CsvTable csv({"input", "lap", "end_s", "iterations", "ms_per_iteration",
                               "cpu_ms_per_iteration", "scored_in_full_per_iteration",
                               "grid_entries", "ancestry_nodes", "rss_mib", "peak_mib",
                               "map_entry_pool_mib", "map_live_entries_mib", "map_tiles_mib",
                               "map_nodes_mib", "map_cache_rows_mib"});
  for (const LapRow& r : rows) {
    csv.AddRow({input.name, std::to_string(r.lap), Num(r.end_s, 6), std::to_string(r.iterations),
                Num(r.ms_per_iteration(), 6), Num(r.cpu_ms_per_iteration(), 6),
                Num(r.full_per_iteration(), 6), std::to_string(r.entries),
                std::to_string(r.nodes), Num(r.rss_mib, 6), Num(r.peak_mib, 6),
                Num(Mib(r.map.entry_blocks), 6), Num(Mib(r.map.live_entries), 6),
                Num(Mib(r.map.tiles), 6), Num(Mib(r.map.nodes), 6),
                Num(Mib(r.map.cache_rows), 6)});
  }
  if (!csv_path.empty()) csv.Write(csv_path);

  if (!png_path.empty()) {
    using dpslam::report::TimeSeries;
    TimeSeries wall{"wall ms per iteration", {}, {}, {31, 119, 180}};
    TimeSeries cpu{"CPU ms per iteration", {}, {}, {255, 127, 14}};
    TimeSeries rss{"resident MiB at the lap's end", {}, {}, {44, 160, 44}};
    TimeSeries peak{"peak MiB so far", {}, {}, {214, 39, 40}};
    TimeSeries pool{"the map's entry pool MiB", {}, {}, {140, 86, 75}};
    TimeSeries entries{"grid entries (millions)", {}, {}, {148, 103, 189}};
    for (const LapRow& r : rows) {
      for (TimeSeries* series : {&wall, &cpu, &rss, &peak, &pool, &entries}) {
        series->t_s.push_back(r.end_s);
      }
      pool.values.push_back(Mib(r.map.entry_blocks));
      wall.values.push_back(r.ms_per_iteration());
      cpu.values.push_back(r.cpu_ms_per_iteration());
      rss.values.push_back(r.rss_mib);
      peak.values.push_back(r.peak_mib);
      entries.values.push_back(static_cast<double>(r.entries) / 1e6);
    }
    const std::vector<dpslam::report::TimePanel> panels = {
        {"ms per iteration", {wall, cpu}},
        {"MiB", {rss, peak, pool}},
        {"grid entries (millions)", {entries}},
    };
    dpslam::report::WritePngFile(
        png_path, dpslam::report::DrawTimePanelsPng(
                      panels, {},
                      input.name + ": lap by lap (one point per lap, at its end), threads " +
                          (threads == 0 ? std::string("all") : std::to_string(threads))));
  }
  return 0;
}
