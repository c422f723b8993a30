#pragma once
// The summary page of `dpslam sweep` (issue 14): one self-contained HTML file with a table per
// scenario (variants side by side), box plots per metric (drawn with OpenCV, embedded as PNG),
// paired comparisons of variants over the same seeds, and the failed runs with their stderr.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dpeval/statistics.hpp"
#include "report/plots.hpp"

namespace dpslam::report {

// One box of a box plot: a label and its values.
struct BoxPlotGroup {
  std::string label;
  std::vector<double> values;
};

// Box plots side by side on one value axis: box from the first to the third quartile, a line at
// the median, whiskers to the furthest values within 1.5 interquartile ranges, the other values
// as open circles, every value as a dot; `bound` as a dashed red line. Groups without values
// get an empty slot. Returns PNG bytes.
std::vector<std::uint8_t> DrawBoxPlotPng(const std::string& title, const std::string& y_title,
                                         const std::vector<BoxPlotGroup>& groups,
                                         std::optional<double> bound, PlotSize size = {360, 280});

// One metric of one variant in a scenario's table.
struct SweepCell {
  dpeval::SampleSummary summary;
  std::optional<double> bound;   // the scenario's expect: bound on this metric
  bool lower_bound = false;      // true: the metric must be >= the bound
  std::size_t within_bound = 0;  // runs that meet it
};

// Per-seed values of B against A for one metric.
struct SweepPairedMetric {
  std::string metric;
  bool higher_is_better = false;
  dpeval::PairedComparison comparison;
  std::vector<std::uint64_t> seeds;  // the paired seeds
  std::vector<double> differences;   // B - A per seed
};

struct SweepComparison {
  std::string a;
  std::string b;
  std::vector<SweepPairedMetric> metrics;
};

struct SweepScenario {
  std::string name;
  std::vector<std::string> variants;
  std::vector<std::size_t> runs;            // per variant: planned runs
  std::vector<std::size_t> finished;        // per variant: complete runs
  std::vector<std::size_t> all_bounds_met;  // per variant: complete runs that met every bound
  std::vector<std::string> metrics;         // table rows
  std::size_t headline_metrics = 0;         // the first rows, shown open; the rest folded away
  std::vector<std::vector<std::optional<SweepCell>>> cells;                  // [metric][variant]
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> box_plots;  // metric, PNG
  std::vector<SweepComparison> comparisons;
};

struct SweepFailure {
  std::string run_dir;
  std::string status;
  int exit_code = -1;
  std::string stderr_tail;
};

struct SweepReportInputs {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;
  std::vector<SweepScenario> scenarios;
  std::vector<SweepFailure> failures;
};

// The whole page as one HTML5 document; text is HTML-escaped.
std::string RenderSweepHtml(const SweepReportInputs& inputs);

}  // namespace dpslam::report
