#pragma once
// The report of `dpslam run` (DESIGN.md section 2, issue 15): one HTML file with the pictures
// embedded as base64 data URIs, the verdict first, and the metrics table with the scenario's
// `expect:` bounds and a pass/fail verdict per bound.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "dpeval/track_health.hpp"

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

// A picture for the report: PNG bytes with a heading and a caption.
struct ReportFigure {
  std::string heading;
  std::string caption;
  std::vector<std::uint8_t> png;
  std::string file_name;  // e.g. "trajectories.png", for WriteReportFiles; empty: not written
};

struct ReportInputs {
  std::string title = "dpslam run report";
  std::string scenario_name;
  std::vector<std::pair<std::string, std::string>> facts;  // (name, value) lines: seed, paths..
  std::vector<MetricEntry> metrics;                         // any order: the table groups them
  std::map<std::string, double> expect;                     // the scenario's bounds
  std::optional<dpeval::TrackHealth> health;  // the lost-track detector's result, if assessed
  std::vector<dpeval::FilterLevel> levels;    // the filter's levels (names, for the verdict)
  std::vector<ReportFigure> main_figures;     // side by side at the top (map, trajectories)
  std::vector<ReportFigure> figures;          // below the metrics
  std::string animation_file;  // a file beside report.html shown as an animated image; or ""
};

// The whole report as one HTML5 document, laid out so that a 1400 x 900 window shows the
// verdict and the main figures without scrolling: a title line with the scenario, the verdict
// (headline, track health, bounds), the main figures side by side (each opens at full
// resolution on a click), one metrics table grouped as report::MetricGroups with readable
// names, units and meanings on hover (the raw key small beside each name; bounds whose metric
// is absent get their own rows), the other figures, the animation and the facts. Pictures are
// embedded as data URIs; only the animation is linked. Text is HTML-escaped.
std::string RenderReportHtml(const ReportInputs& inputs);

// Renders and writes the report to `path` atomically.
void WriteReportHtml(const std::filesystem::path& path, const ReportInputs& inputs);

// Writes `dir`/report.html and every figure that has a file_name as `dir`/file_name (PNG),
// each atomically.
void WriteReportFiles(const std::filesystem::path& dir, const ReportInputs& inputs);

}  // namespace dpslam::report
