#pragma once
// Aggregation of a sweep (issue 14): what every run of the plan gave, into DIR/results.csv (one
// row per planned run), DIR/summary.csv (per scenario, variant and metric: count, mean, sd,
// min, median, max, bound and runs within it) and DIR/summary.html (report/sweep_report.hpp).
// Metric directions and bound directions come from dpeval::IsLowerBound.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep_execute.hpp"
#include "cli/sweep_plan.hpp"
#include "report/html_report.hpp"

namespace dpslam::cli {

// What one planned run gave.
struct RunRecord {
  PlannedRun run;
  std::string status = "pending";            // the outcome's status, or "pending" without one
  std::optional<RunOutcome> outcome;         // for this input hash
  bool done = false;                         // IsRunDone
  std::vector<report::MetricEntry> metrics;  // metrics.json of a done run, in its order
  std::optional<bool> bounds_met;            // every expect: bound held (done runs)
  std::optional<double> map_wall_s;          // run.json: the filter's wall and CPU seconds
  std::optional<double> map_cpu_s;
};

// Reads every run folder of the plan. Throws InputError for an unreadable metrics.json or
// run.json of a done run.
std::vector<RunRecord> CollectRuns(const SweepPlan& plan, const std::filesystem::path& dir);

// The value columns of results.csv after the run's identity and status, in order: every
// metric of metrics.json (first seen order), then bounds_met, wall_s, cpu_s, peak_memory_mb,
// map_wall_s, map_cpu_s.
std::vector<std::string> ValueColumns(const std::vector<RunRecord>& records);

// Value of `column` (from ValueColumns) for a record; nullopt when it has none.
std::optional<double> ColumnValue(const RunRecord& record, const std::string& column);

// results.csv: index, scenario, variant, seed, filter_seed, status, exit_code, then the
// value columns; empty cells for missing values; numbers in shortest round-trip form.
std::string ResultsCsv(const std::vector<RunRecord>& records);

// summary.csv: scenario, variant, metric, runs, count, mean, sd, min, median, max, bound,
// bound_kind (<= or >=), within_bound; one row per scenario, variant and value column.
std::string SummaryCsv(const SweepPlan& plan, const std::vector<RunRecord>& records);

// Writes results.csv, summary.csv and summary.html into `dir` (each atomically).
void WriteAggregates(const SweepPlan& plan, const std::filesystem::path& dir,
                     const std::vector<RunRecord>& records);

}  // namespace dpslam::cli
