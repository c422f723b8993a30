#pragma once
// The self-contained report of `dpslam run` (DESIGN.md section 2): one HTML file with the
// pictures embedded as base64 data URIs and the metrics table with the scenario's `expect:`
// bounds and a pass/fail verdict per bound.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace dpslam::report {

// Standard base64 (RFC 4648, with '=' padding) of `bytes`.
std::string Base64Encode(std::span<const std::uint8_t> bytes);

// `text` with &, <, >, " and ' as HTML entities.
std::string EscapeHtml(const std::string& text);

// A metric value as a reader wants it: up to 4 significant digits, integers without a point,
// "n/a" for none.
std::string FormatMetricValue(const std::optional<double>& value);

// The style sheet of the reports (tables, verdict colours, figures).
const char* ReportCss();

// A metric as it goes into metrics.json: a value, or null when it does not apply.
using MetricEntry = std::pair<std::string, std::optional<double>>;

// The metric an `expect:` key bounds: the key itself when it names a metric, else the key
// without a trailing `_min` or `_max`.
std::string BoundedMetric(const std::string& expect_key,
                          const std::vector<MetricEntry>& metrics);

// One bound from the scenario's `expect:` map, checked against the metrics.
struct BoundCheck {
  std::string expect_key;          // as written in the scenario
  std::string metric;              // the metric it bounds
  double bound = 0.0;
  bool lower = false;              // true: metric >= bound; false: metric <= bound
  std::optional<double> value;     // the metric's value; nullopt when missing or null (a fail)
  bool pass = false;
};

// Checks every `expect:` bound in key order. A bound on a missing or null metric fails.
std::vector<BoundCheck> CheckBounds(const std::vector<MetricEntry>& metrics,
                                    const std::map<std::string, double>& expect);

// True when every check passes (also when there are none).
bool AllPass(const std::vector<BoundCheck>& checks);

// A picture for the report: PNG bytes with a heading, a caption, and the metrics it shows
// (listed beside it with their bounds and verdicts).
struct ReportFigure {
  std::string heading;
  std::string caption;
  std::vector<std::uint8_t> png;
  std::vector<std::string> metric_keys;  // shown beside the picture, in this order
  std::string file_name;                 // e.g. "trajectories.png", for WriteReportFiles
};

struct ReportInputs {
  std::string title = "dpslam run report";
  std::string scenario_name;
  std::vector<std::pair<std::string, std::string>> facts;  // (name, value) lines: seed, paths..
  std::vector<MetricEntry> metrics;                         // in display order
  std::map<std::string, double> expect;                     // the scenario's bounds
  std::vector<ReportFigure> figures;
};

// The whole report as one HTML5 document: title, scenario name, facts, a verdict line, the
// metrics table (metric / value / bound / pass-fail; bounds whose metric is absent get their
// own rows), then the figures as <img src="data:image/png;base64,..."> each with a small table
// of its metrics and their bounds beside it. Text is HTML-escaped.
std::string RenderReportHtml(const ReportInputs& inputs);

// Renders and writes the report to `path` atomically.
void WriteReportHtml(const std::filesystem::path& path, const ReportInputs& inputs);

// Writes `dir`/report.html and every figure that has a file_name as `dir`/file_name (PNG),
// each atomically.
void WriteReportFiles(const std::filesystem::path& dir, const ReportInputs& inputs);

}  // namespace dpslam::report
