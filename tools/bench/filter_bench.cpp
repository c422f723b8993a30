// ms per iteration and peak memory of DP-SLAM against P (S = 10 P) on a fixed log, flat or
// hierarchical (issue 12; DESIGN.md section 7). One command per table of BENCHMARKS.md, e.g.
//   build/release/bin/dpslam_filter_bench --scans=60
//   build/release/bin/dpslam_filter_bench --input=scenarios/loop_1lap.yaml --scans=120
//       --particles=50,100,200,500,1000,2000,5000,10000 --csv=p_sweep.csv
//   build/release/bin/dpslam_filter_bench --backend=reference --particles=10,30,50,100,200
// Flags: --input=loop5|SCENARIO.yaml (loop5: the authors' log, default options; a scenario is
// simulated with its seed and mapped with its slam: block), --scans=N (first N scans fed),
// --particles=P1,P2,... , --threads=T1,T2,... (0 = all cores), --backend=ancestry|reference
// (reference: per-particle map copies, tests/testing/reference_filter.hpp, single-threaded),
// --mode=flat|hierarchical (hierarchical: P and S = 10 P at every level, the input's other
// hierarchy options; `ms/iter` is then the time of every level's steps per scan-level step, and
// the grid and cache columns are left empty; ancestry backend only),
// --csv=FILE (rewritten after every row), --png=FILE (ms per iteration against P on log-log
// axes, one curve per thread count with its fit, drawn after the last row). Each row maps the
// scans from scratch; `ms/iter` is the mean wall time of the processed scans after the first,
// `us/iter/P` that per particle in microseconds, `cpu ms/it` the row's CPU time of all threads
// per iteration (steadier on a shared machine), `peak MiB` the process's peak resident memory
// during that row (reset before it). Over the rows with P >= 100 of one thread count it prints
// the fit ms = a P^b.

#include <cmath>
#include <memory>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_support.hpp"
#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/slam_filter.hpp"
#include "report/plots.hpp"
#include "testing/reference_filter.hpp"

namespace {

using dpslam::bench::Num;

std::vector<std::size_t> ParseList(const std::string& text) {
  std::vector<std::size_t> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(std::stoul(item));
  return values;
}

struct RowResult {
  std::size_t iterations = 0;
  double ms_per_iteration = 0.0;
  double cpu_ms_per_iteration = 0.0;  // the whole row's CPU time (first scan included) / iterations
  double peak_mib = 0.0;
  std::size_t entries = 0;
  std::size_t nodes = 0;
  double cache_rows = 0.0;
  double after_cheap = 0.0;
  bool has_map_counts = true;  // entries, nodes and cache rows (the flat filter's)
};

template <class Filter>
RowResult RunRow(const dpslam::bench::BenchInput& input, const dpslam::SlamOptions& options) {
  dpslam::bench::ResetPeakResident();
  RowResult row;
  const double cpu_start = dpslam::bench::ProcessCpuSeconds();
  {
    Filter filter(options);
    for (const auto& scan : input.scans) filter.ProcessScan(scan);
    double total_ms = 0.0;
    double rows = 0.0;
    double cheap = 0.0;
    for (const auto& s : filter.Statistics()) {
      if (s.iteration == 0) continue;
      total_ms += s.ms;
      rows += static_cast<double>(s.cache_rows);
      cheap += static_cast<double>(s.after_cheap);
      ++row.iterations;
    }
    const auto n = static_cast<double>(row.iterations);
    row.ms_per_iteration = total_ms / n;
    row.cache_rows = rows / n;
    row.after_cheap = cheap / n;
    row.entries = filter.Map().EntryCount();
    row.nodes = filter.Map().NodeCount();
    row.peak_mib = dpslam::bench::PeakResidentMiB();
  }
  const double cpu_s = dpslam::bench::ProcessCpuSeconds() - cpu_start;
  row.cpu_ms_per_iteration = 1000.0 * cpu_s / static_cast<double>(row.iterations);
  return row;
}

// The hierarchical filter through the tools' interface: the time of all levels' steps, counted
// per step of the scan level (the work the filter does for each processed scan).
RowResult RunHierarchicalRow(const dpslam::bench::BenchInput& input,
                             const dpslam::SlamOptions& options) {
  dpslam::bench::ResetPeakResident();
  RowResult row;
  row.has_map_counts = false;
  const double cpu_start = dpslam::bench::ProcessCpuSeconds();
  {
    const std::unique_ptr<dpslam::SlamFilter> filter = dpslam::MakeSlamFilter(options);
    for (const auto& scan : input.scans) filter->ProcessScan(scan);
    filter->Finish();
    double total_ms = 0.0;
    double cheap = 0.0;
    for (std::size_t level = 0; level < filter->LevelCount(); ++level) {
      for (const auto& s : filter->Statistics(level)) {
        if (level == 0 && s.iteration == 0) continue;
        total_ms += s.ms;
        if (level == 0) {
          cheap += static_cast<double>(s.after_cheap);
          ++row.iterations;
        }
      }
    }
    const auto n = static_cast<double>(row.iterations);
    row.ms_per_iteration = total_ms / n;
    row.after_cheap = cheap / n;
    row.peak_mib = dpslam::bench::PeakResidentMiB();
  }
  const double cpu_s = dpslam::bench::ProcessCpuSeconds() - cpu_start;
  row.cpu_ms_per_iteration = 1000.0 * cpu_s / static_cast<double>(row.iterations);
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  using dpslam::bench::FlagValue;
  const std::string source = FlagValue(argc, argv, "input", "loop5");
  const std::size_t scans = std::stoul(FlagValue(argc, argv, "scans", "60"));
  const auto particles = ParseList(FlagValue(argc, argv, "particles", "10,30,50,100,200"));
  const auto threads = ParseList(FlagValue(argc, argv, "threads", "0,1"));
  const std::string backend = FlagValue(argc, argv, "backend", "ancestry");
  const std::string mode = FlagValue(argc, argv, "mode", "flat");
  const std::string csv_path = FlagValue(argc, argv, "csv", "");
  const std::string png_path = FlagValue(argc, argv, "png", "");
  if (backend != "ancestry" && backend != "reference") {
    std::fprintf(stderr, "--backend must be ancestry or reference\n");
    return 2;
  }
  if (mode != "flat" && mode != "hierarchical") {
    std::fprintf(stderr, "--mode must be flat or hierarchical\n");
    return 2;
  }
  const bool hierarchical = mode == "hierarchical";
  if (hierarchical && backend != "ancestry") {
    std::fprintf(stderr, "--mode=hierarchical runs the ancestry backend only\n");
    return 2;
  }

  const dpslam::bench::BenchInput input = dpslam::bench::LoadBenchInput(source, scans);
  std::printf("input %s, %zu scans fed, backend %s, %s\n", input.name.c_str(),
              input.scans.size(), backend.c_str(), mode.c_str());
  std::printf("%8s %8s %7s %6s %10s %10s %14s %9s %11s %7s %11s %10s\n", "P", "S", "threads",
              "iters", "ms/iter", "cpu ms/it", "us/iter/P", "peak MiB", "entries", "nodes",
              "cache rows", "after cheap");
  dpslam::bench::CsvTable csv({"input", "backend", "mode", "P", "S", "threads", "iterations",
                               "ms_per_iteration", "cpu_ms_per_iteration", "peak_mib",
                               "grid_entries", "ancestry_nodes", "cache_rows_mean",
                               "after_cheap_mean"});
  // The plot's curves: per thread count its rows and, dashed, its fit.
  using dpslam::report::XySeries;
  std::vector<XySeries> curves;
  XySeries linear{"linear in P (through the first fitted row)", {}, {}, {150, 150, 150}, true};
  const std::vector<dpslam::report::Rgb> colours = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},
                                                    {214, 39, 40}};
  for (const std::size_t t : threads) {
    std::vector<double> fit_p, fit_ms;
    const dpslam::report::Rgb colour = colours[curves.size() / 2 % colours.size()];
    XySeries measured{backend + ", " + mode + ", threads " +
                          (t == 0 ? std::string("all") : std::to_string(t)),
                      {}, {}, colour};
    for (const std::size_t p : particles) {
      dpslam::SlamOptions options = input.options;
      options.filter.particles = p;
      options.filter.samples = 10 * p;
      options.filter.max_memory_bytes = dpslam::bench::BenchMemoryBudget();
      options.filter.threads = backend == "reference" ? 1 : t;
      options.filter.mode = hierarchical ? dpslam::FilterMode::kHierarchical
                                         : dpslam::FilterMode::kFlat;
      options.hierarchy.particles = p;
      options.hierarchy.samples = 10 * p;
      const RowResult row = hierarchical ? RunHierarchicalRow(input, options)
                            : backend == "reference"
                                ? RunRow<dpslam::testing::ReferenceFilter>(input, options)
                                : RunRow<dpslam::FlatFilter>(input, options);
      // The grid's columns, empty in the CSV and "-" in the table when the row has none.
      const std::string entries = row.has_map_counts ? std::to_string(row.entries) : "";
      const std::string nodes = row.has_map_counts ? std::to_string(row.nodes) : "";
      const std::string rows = row.has_map_counts ? Num(row.cache_rows, 6) : "";
      char rows_shown[32] = "-";
      if (row.has_map_counts) std::snprintf(rows_shown, sizeof rows_shown, "%.0f", row.cache_rows);
      std::printf("%8zu %8zu %7zu %6zu %10.2f %10.2f %14.2f %9.1f %11s %7s %11s %10.1f\n", p,
                  10 * p, options.filter.threads, row.iterations, row.ms_per_iteration,
                  row.cpu_ms_per_iteration, 1000.0 * row.ms_per_iteration / static_cast<double>(p),
                  row.peak_mib, row.has_map_counts ? entries.c_str() : "-",
                  row.has_map_counts ? nodes.c_str() : "-", rows_shown, row.after_cheap);
      std::fflush(stdout);
      csv.AddRow({input.name, backend, mode, std::to_string(p), std::to_string(10 * p),
                  std::to_string(options.filter.threads), std::to_string(row.iterations),
                  Num(row.ms_per_iteration, 6), Num(row.cpu_ms_per_iteration, 6),
                  Num(row.peak_mib, 6), entries, nodes, rows, Num(row.after_cheap, 6)});
      csv.Write(csv_path);  // after every row, so that a sweep stopped early keeps its rows
      measured.x.push_back(static_cast<double>(p));
      measured.y.push_back(row.ms_per_iteration);
      if (p >= 100) {
        fit_p.push_back(static_cast<double>(p));
        fit_ms.push_back(row.ms_per_iteration);
      }
    }
    curves.push_back(measured);
    XySeries fitted{"", {}, {}, colour, true};
    if (fit_p.size() >= 2) {
      const auto fit = dpslam::bench::FitPowerLaw(fit_p, fit_ms);
      std::printf("threads %zu, P >= 100: ms per iteration = %.4g P^%.3f\n", t, fit.a, fit.b);
      char label[96];
      std::snprintf(label, sizeof label, "fit over P >= 100: %.3g P^%.2f", fit.a, fit.b);
      fitted.label = label;
      // Over every row's P, so that the fit shows beside the rows it leaves out.
      for (const double p : {measured.x.front(), measured.x.back()}) {
        fitted.x.push_back(p);
        fitted.y.push_back(fit.a * std::pow(p, fit.b));
      }
      if (linear.x.empty()) {  // the goal's shape: cost in proportion to P
        linear.x = {measured.x.front(), measured.x.back()};
        const double at = fit_ms.front() / fit_p.front();
        linear.y = {at * linear.x[0], at * linear.x[1]};
      }
    }
    curves.push_back(fitted);
    if (backend == "reference") break;  // single-threaded: one pass over P is enough
  }
  if (!png_path.empty()) {
    std::vector<XySeries> drawn;
    if (!linear.x.empty()) drawn.push_back(linear);
    for (const XySeries& curve : curves) {
      if (!curve.x.empty()) drawn.push_back(curve);
    }
    dpslam::report::WritePngFile(
        png_path, dpslam::report::DrawLogLogPng(
                      drawn, "kept particles P (S = 10 P)", "ms per iteration",
                      input.name + ": ms per iteration against P, " +
                          std::to_string(input.scans.size()) + " scans"));
  }
  return 0;
}
