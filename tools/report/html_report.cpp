#include "report/html_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "dpeval/metric_direction.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::report {
namespace {

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

const std::optional<double>* FindMetric(const std::vector<MetricEntry>& metrics,
                                        const std::string& key) {
  for (const MetricEntry& m : metrics) {
    if (m.first == key) return &m.second;
  }
  return nullptr;
}

}  // namespace

std::string EscapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string FormatMetricValue(const std::optional<double>& value) {
  if (!value) return "n/a";
  const double v = *value;
  if (!std::isfinite(v)) return fmt::format("{}", v);
  if (v == std::round(v) && std::abs(v) < 1e9) return fmt::format("{:.0f}", v);
  return fmt::format("{:.4g}", v);
}

namespace {

// One table row: metric, value ("missing" when `value` is null), its bounds and verdicts.
std::string MetricRow(const std::string& metric, const std::optional<double>* value,
                      const std::vector<BoundCheck>& checks) {
  std::string bounds, results;
  for (const BoundCheck& c : checks) {
    if (c.metric != metric) continue;
    if (!bounds.empty()) bounds += "<br>", results += "<br>";
    bounds += fmt::format("{} {}", c.lower ? "&ge;" : "&le;", FormatMetricValue(c.bound));
    results += c.pass ? "<span class=\"pass\">pass</span>" : "<span class=\"fail\">FAIL</span>";
  }
  return fmt::format(
      "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}</td></tr>\n",
      EscapeHtml(metric), value != nullptr ? FormatMetricValue(*value) : "missing", bounds, results);
}

}  // namespace

const char* ReportCss() {
  return R"(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 2em auto;
       max-width: 1000px; color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ddd; }
.facts td { padding: 0 1em 0 0; color: #555; }
table.metrics { border-collapse: collapse; margin-top: 0.5em; }
table.metrics th, table.metrics td { border: 1px solid #ccc; padding: 0.25em 0.8em; }
table.metrics th { background: #f2f2f2; text-align: left; }
table.metrics td.num { text-align: right; font-variant-numeric: tabular-nums; }
.pass { color: #1a7f37; font-weight: bold; }
.fail { color: #cf222e; font-weight: bold; }
.verdict { font-size: 1.1em; margin: 0.8em 0; }
figure { margin: 1em 0; display: flex; flex-wrap: wrap; gap: 1em; align-items: flex-start; }
figure img { max-width: 760px; width: 100%; border: 1px solid #ddd; }
figure table.metrics { font-size: 0.9em; }
figcaption { color: #555; font-size: 0.9em; flex-basis: 100%; }
)";
}

std::string Base64Encode(std::span<const std::uint8_t> bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) |
                            std::uint32_t{bytes[i + 2]};
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += kAlphabet[n & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) {
    const std::uint32_t n = std::uint32_t{bytes[i]} << 16;
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += "==";
  } else if (rest == 2) {
    const std::uint32_t n = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += kAlphabet[(n >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string BoundedMetric(const std::string& expect_key,
                          const std::vector<MetricEntry>& metrics) {
  if (FindMetric(metrics, expect_key) != nullptr) return expect_key;
  for (const char* suffix : {"_min", "_max"}) {
    if (EndsWith(expect_key, suffix)) return expect_key.substr(0, expect_key.size() - 4);
  }
  return expect_key;
}

std::vector<BoundCheck> CheckBounds(const std::vector<MetricEntry>& metrics,
                                    const std::map<std::string, double>& expect) {
  std::vector<BoundCheck> checks;
  for (const auto& [key, bound] : expect) {
    BoundCheck check;
    check.expect_key = key;
    check.metric = BoundedMetric(key, metrics);
    check.bound = bound;
    check.lower = dpeval::IsLowerBound(key);
    if (const std::optional<double>* value = FindMetric(metrics, check.metric)) {
      check.value = *value;
    }
    check.pass = check.value && std::isfinite(*check.value) &&
                 (check.lower ? *check.value >= bound : *check.value <= bound);
    checks.push_back(check);
  }
  return checks;
}

bool AllPass(const std::vector<BoundCheck>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const BoundCheck& c) { return c.pass; });
}

std::string RenderReportHtml(const ReportInputs& inputs) {
  const std::vector<BoundCheck> checks = CheckBounds(inputs.metrics, inputs.expect);
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n",
                      EscapeHtml(inputs.title + (inputs.scenario_name.empty()
                                                 ? std::string()
                                                 : ": " + inputs.scenario_name)),
                      ReportCss());
  html += fmt::format("<h1>{}</h1>\n", EscapeHtml(inputs.title));
  if (!inputs.scenario_name.empty()) {
    html += fmt::format("<p>Scenario: <b>{}</b></p>\n", EscapeHtml(inputs.scenario_name));
  }
  if (!inputs.facts.empty()) {
    html += "<table class=\"facts\">\n";
    for (const auto& [name, value] : inputs.facts) {
      html += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", EscapeHtml(name), EscapeHtml(value));
    }
    html += "</table>\n";
  }
  const std::size_t failed = static_cast<std::size_t>(
      std::count_if(checks.begin(), checks.end(), [](const BoundCheck& c) { return !c.pass; }));
  if (checks.empty()) {
    html += "<p class=\"verdict\">No expectations set.</p>\n";
  } else if (failed == 0) {
    html += fmt::format("<p class=\"verdict pass\">All {} expectations met.</p>\n", checks.size());
  } else {
    html += fmt::format("<p class=\"verdict fail\">{} of {} expectations failed.</p>\n", failed,
                        checks.size());
  }

  html += "<h2>Metrics</h2>\n<table class=\"metrics\">\n";
  html += "<tr><th>metric</th><th>value</th><th>bound</th><th>result</th></tr>\n";
  std::set<std::string> shown;
  for (const MetricEntry& m : inputs.metrics) {
    html += MetricRow(m.first, &m.second, checks);
    shown.insert(m.first);
  }
  for (const BoundCheck& c : checks) {  // bounds on metrics that were not computed
    if (shown.count(c.metric) != 0) continue;
    html += MetricRow(c.metric, nullptr, checks);
    shown.insert(c.metric);
  }
  html += "</table>\n";

  for (const ReportFigure& figure : inputs.figures) {
    html += fmt::format("<h2>{}</h2>\n<figure>\n<img alt=\"{}\" src=\"data:image/png;base64,",
                        EscapeHtml(figure.heading), EscapeHtml(figure.heading));
    html += Base64Encode(figure.png);
    html += "\">\n";
    if (!figure.metric_keys.empty()) {
      html += "<table class=\"metrics\">\n";
      html += "<tr><th>metric</th><th>value</th><th>bound</th><th>result</th></tr>\n";
      for (const std::string& key : figure.metric_keys) {
        html += MetricRow(key, FindMetric(inputs.metrics, key), checks);
      }
      html += "</table>\n";
    }
    if (!figure.caption.empty()) {
      html += fmt::format("<figcaption>{}</figcaption>\n", EscapeHtml(figure.caption));
    }
    html += "</figure>\n";
  }
  html += "</body>\n</html>\n";
  return html;
}

void WriteReportHtml(const std::filesystem::path& path, const ReportInputs& inputs) {
  WriteFileAtomically(path, RenderReportHtml(inputs));
}

void WriteReportFiles(const std::filesystem::path& dir, const ReportInputs& inputs) {
  for (const ReportFigure& figure : inputs.figures) {
    if (figure.file_name.empty()) continue;
    WriteFileAtomically(
        dir / figure.file_name,
        std::string_view(reinterpret_cast<const char*>(figure.png.data()), figure.png.size()),
        true);
  }
  WriteReportHtml(dir / "report.html", inputs);
}

}  // namespace dpslam::report
