#include "cli/sweep_results.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "dpeval/metric_direction.hpp"
#include "dpeval/statistics.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "report/sweep_report.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

const char* const kTimingColumns[] = {"wall_s", "cpu_s", "peak_memory_mb", "map_wall_s",
                                      "map_cpu_s"};

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), 0, "", "cannot open file");
  try {
    return nlohmann::json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string(), 0, "", std::string("malformed JSON: ") + e.what());
  }
}

std::vector<report::MetricEntry> ReadMetrics(const fs::path& path) {
  nlohmann::ordered_json json;
  {
    std::ifstream in(path, std::ios::binary);
    try {
      json = nlohmann::ordered_json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
    } catch (const nlohmann::json::exception& e) {
      throw InputError(path.string(), 0, "", std::string("malformed JSON: ") + e.what());
    }
  }
  if (!json.is_object()) throw InputError(path.string(), 0, "", "expected an object of metrics");
  std::vector<report::MetricEntry> metrics;
  for (const auto& [key, value] : json.items()) {
    if (value.is_number()) {
      metrics.emplace_back(key, value.get<double>());
    } else if (value.is_null()) {
      metrics.emplace_back(key, std::nullopt);
    } else {
      throw InputError(path.string(), 0, key, "must be a number or null");
    }
  }
  return metrics;
}

std::string FormatNumber(const std::optional<double>& value) {
  return value ? fmt::format("{}", *value) : std::string();
}

std::optional<double> MetricValue(const RunRecord& record, const std::string& metric) {
  for (const auto& [key, value] : record.metrics) {
    if (key == metric) return value;
  }
  return std::nullopt;
}

// The metrics that a bound of `record`'s scenario names, and whether the record meets them.
std::map<std::string, const report::BoundCheck*> ChecksByMetric(
    const std::vector<report::BoundCheck>& checks) {
  std::map<std::string, const report::BoundCheck*> by_metric;
  for (const report::BoundCheck& c : checks) by_metric.emplace(c.metric, &c);
  return by_metric;
}

std::vector<const RunRecord*> Group(const std::vector<RunRecord>& records,
                                    const std::string& scenario, const std::string& variant) {
  std::vector<const RunRecord*> group;
  for (const RunRecord& r : records) {
    if (r.run.scenario == scenario && r.run.variant == variant) group.push_back(&r);
  }
  return group;
}

// The headline metrics of a scenario: ATE RMSE, the bounded metrics, the CPU time.
std::vector<std::string> HeadlineMetrics(const std::vector<const RunRecord*>& runs,
                                         const std::vector<std::string>& columns) {
  std::set<std::string> wanted = {"ate_rmse_m", "cpu_s"};
  for (const RunRecord* r : runs) {
    for (const report::BoundCheck& c : report::CheckBounds(r->metrics, r->run.expect)) {
      wanted.insert(c.metric);
    }
  }
  std::vector<std::string> headline;
  for (const std::string& column : columns) {
    if (wanted.count(column) != 0) headline.push_back(column);
  }
  return headline;
}

report::SweepCell MakeCell(const std::vector<const RunRecord*>& group, const std::string& metric,
                           std::vector<double>& values) {
  report::SweepCell cell;
  for (const RunRecord* r : group) {
    if (!r->done) continue;
    const std::optional<double> value = ColumnValue(*r, metric);
    if (!value) continue;
    values.push_back(*value);
    const std::vector<report::BoundCheck> checks = report::CheckBounds(r->metrics, r->run.expect);
    const auto by_metric = ChecksByMetric(checks);
    if (const auto it = by_metric.find(metric); it != by_metric.end()) {
      if (!cell.bound) cell.bound = it->second->bound, cell.lower_bound = it->second->lower;
      cell.within_bound += it->second->pass ? 1 : 0;
    }
  }
  cell.summary = dpeval::Summarise(values);
  return cell;
}

report::SweepComparison Compare(const std::vector<RunRecord>& records, const std::string& scenario,
                                const std::string& a, const std::string& b,
                                const std::vector<std::string>& metrics) {
  report::SweepComparison comparison{a, b, {}};
  const auto group_a = Group(records, scenario, a), group_b = Group(records, scenario, b);
  for (const std::string& metric : metrics) {
    report::SweepPairedMetric paired;
    paired.metric = metric;
    paired.higher_is_better = dpeval::HigherIsBetter(metric);
    std::vector<double> values_a, values_b;
    for (const RunRecord* ra : group_a) {
      for (const RunRecord* rb : group_b) {
        if (ra->run.seed != rb->run.seed || !ra->done || !rb->done) continue;
        const auto va = ColumnValue(*ra, metric), vb = ColumnValue(*rb, metric);
        if (!va || !vb) continue;
        values_a.push_back(*va);
        values_b.push_back(*vb);
        paired.seeds.push_back(ra->run.seed);
        paired.differences.push_back(*vb - *va);
      }
    }
    paired.comparison = dpeval::ComparePaired(values_a, values_b, paired.higher_is_better);
    comparison.metrics.push_back(std::move(paired));
  }
  return comparison;
}

report::SweepReportInputs MakeSweepReport(const SweepPlan& plan,
                                          const std::vector<RunRecord>& records) {
  report::SweepReportInputs inputs;
  inputs.title = "dpslam sweep: " + plan.name;
  std::size_t done = 0, failed = 0;
  for (const RunRecord& r : records) {
    done += r.done ? 1 : 0;
    failed += (!r.done && r.outcome) ? 1 : 0;
  }
  inputs.facts = {
      {"sweep file", plan.sweep_file},
      {"program", "dpslam " + plan.version},
      {"runs", fmt::format("{} planned: {} complete, {} failed, {} not run", records.size(), done,
                           failed, records.size() - done - failed)},
      {"scenarios x variants",
       fmt::format("{} x {}", plan.scenarios.size(), plan.variants.size())}};
  const std::vector<std::string> columns = ValueColumns(records);
  for (const std::string& scenario : plan.scenarios) {
    report::SweepScenario table;
    table.name = scenario;
    table.variants = plan.variants;
    std::vector<const RunRecord*> all;
    for (const RunRecord& r : records) {
      if (r.run.scenario == scenario) all.push_back(&r);
    }
    const std::vector<std::string> headline = HeadlineMetrics(all, columns);
    table.metrics = headline;
    table.headline_metrics = headline.size();
    for (const std::string& c : columns) {
      if (std::find(headline.begin(), headline.end(), c) == headline.end())
        table.metrics.push_back(c);
    }
    for (const std::string& variant : plan.variants) {
      const auto group = Group(records, scenario, variant);
      std::size_t finished = 0, met = 0;
      for (const RunRecord* r : group) {
        finished += r->done ? 1 : 0;
        met += r->bounds_met.value_or(false) ? 1 : 0;
      }
      table.runs.push_back(group.size());
      table.finished.push_back(finished);
      table.all_bounds_met.push_back(met);
    }
    for (const std::string& metric : table.metrics) {
      std::vector<std::optional<report::SweepCell>> row;
      std::vector<report::BoxPlotGroup> boxes;
      std::optional<double> bound;
      for (const std::string& variant : plan.variants) {
        std::vector<double> values;
        const report::SweepCell cell = MakeCell(Group(records, scenario, variant), metric, values);
        if (cell.bound && !bound) bound = cell.bound;
        row.push_back(cell);
        boxes.push_back({variant, values});
      }
      table.cells.push_back(std::move(row));
      if (std::find(headline.begin(), headline.end(), metric) != headline.end()) {
        const std::string direction =
            dpeval::HigherIsBetter(metric) ? "higher is better" : "lower is better";
        table.box_plots.emplace_back(
            metric, report::DrawBoxPlotPng(scenario + ": " + metric, direction, boxes, bound));
      }
    }
    for (const auto& [a, b] : plan.comparisons) {
      table.comparisons.push_back(Compare(records, scenario, a, b, headline));
    }
    inputs.scenarios.push_back(std::move(table));
  }
  for (const RunRecord& r : records) {
    if (r.done || !r.outcome) continue;
    inputs.failures.push_back(
        {r.run.dir, r.outcome->status, r.outcome->exit_code, r.outcome->stderr_tail});
  }
  return inputs;
}

}  // namespace

std::vector<RunRecord> CollectRuns(const SweepPlan& plan, const std::filesystem::path& dir) {
  std::vector<RunRecord> records;
  for (const PlannedRun& run : plan.runs) {
    RunRecord record;
    record.run = run;
    const fs::path run_dir = dir / run.dir;
    std::optional<RunOutcome> outcome = ReadOutcome(run_dir);
    if (outcome && outcome->input_hash == run.input_hash) {
      record.outcome = outcome;
      record.status = outcome->status;
    }
    record.done = IsRunDone(run, dir);
    if (record.done) {
      record.metrics = ReadMetrics(run_dir / "metrics.json");
      record.bounds_met = report::AllPass(report::CheckBounds(record.metrics, run.expect));
      std::error_code error;
      if (fs::is_regular_file(run_dir / "run.json", error)) {
        const nlohmann::json run_json = ReadJson(run_dir / "run.json");
        if (run_json.contains("wall_s")) record.map_wall_s = run_json["wall_s"].get<double>();
        if (run_json.contains("cpu_s")) record.map_cpu_s = run_json["cpu_s"].get<double>();
      }
    }
    records.push_back(std::move(record));
  }
  return records;
}

std::vector<std::string> ValueColumns(const std::vector<RunRecord>& records) {
  std::vector<std::string> columns;
  std::set<std::string> seen;
  for (const RunRecord& r : records) {
    for (const auto& [key, value] : r.metrics) {
      if (seen.insert(key).second) columns.push_back(key);
    }
  }
  columns.push_back("bounds_met");
  for (const char* timing : kTimingColumns) columns.push_back(timing);
  return columns;
}

std::optional<double> ColumnValue(const RunRecord& record, const std::string& column) {
  if (column == "bounds_met") {
    if (!record.bounds_met) return std::nullopt;
    return *record.bounds_met ? 1.0 : 0.0;
  }
  if (column == "map_wall_s") return record.map_wall_s;
  if (column == "map_cpu_s") return record.map_cpu_s;
  if (column == "wall_s" || column == "cpu_s" || column == "peak_memory_mb") {
    if (!record.outcome) return std::nullopt;
    if (column == "wall_s") return record.outcome->wall_s;
    if (column == "cpu_s") return record.outcome->cpu_s;
    return static_cast<double>(record.outcome->peak_memory_kb) / 1024.0;
  }
  return MetricValue(record, column);
}

std::string ResultsCsv(const std::vector<RunRecord>& records) {
  const std::vector<std::string> columns = ValueColumns(records);
  std::string csv = "index,scenario,variant,seed,filter_seed,status,exit_code";
  for (const std::string& c : columns) csv += "," + c;
  csv += "\n";
  for (const RunRecord& r : records) {
    csv += fmt::format("{},{},{},{},{},{},{}", r.run.index, r.run.scenario, r.run.variant,
                       r.run.seed, r.run.filter_seed, r.status,
                       r.outcome ? std::to_string(r.outcome->exit_code) : std::string());
    for (const std::string& c : columns) csv += "," + FormatNumber(ColumnValue(r, c));
    csv += "\n";
  }
  return csv;
}

std::string SummaryCsv(const SweepPlan& plan, const std::vector<RunRecord>& records) {
  const std::vector<std::string> columns = ValueColumns(records);
  std::string csv =
      "scenario,variant,metric,runs,count,mean,sd,min,median,max,bound,bound_kind,within_bound\n";
  for (const std::string& scenario : plan.scenarios) {
    for (const std::string& variant : plan.variants) {
      const auto group = Group(records, scenario, variant);
      for (const std::string& metric : columns) {
        std::vector<double> values;
        const report::SweepCell cell = MakeCell(group, metric, values);
        const dpeval::SampleSummary& s = cell.summary;
        const bool any = s.count > 0;
        csv +=
            fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", scenario, variant, metric,
                        group.size(), s.count, any ? FormatNumber(s.mean) : "", FormatNumber(s.sd),
                        any ? FormatNumber(s.min) : "", any ? FormatNumber(s.median) : "",
                        any ? FormatNumber(s.max) : "", FormatNumber(cell.bound),
                        cell.bound ? (cell.lower_bound ? ">=" : "<=") : "",
                        cell.bound ? std::to_string(cell.within_bound) : "");
      }
    }
  }
  return csv;
}

void WriteAggregates(const SweepPlan& plan, const std::filesystem::path& dir,
                     const std::vector<RunRecord>& records) {
  WriteFileAtomically(dir / "results.csv", ResultsCsv(records));
  WriteFileAtomically(dir / "summary.csv", SummaryCsv(plan, records));
  WriteFileAtomically(dir / "summary.html",
                      report::RenderSweepHtml(MakeSweepReport(plan, records)));
}

}  // namespace dpslam::cli
