#include "report/html_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "dpeval/metric_direction.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "report/metric_catalog.hpp"
#include "report/verdict.hpp"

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

// One table row: readable name (meaning on hover, raw key small), value with unit ("missing"
// when `value` is null), its bounds and verdicts.
std::string MetricRow(const std::string& metric, const std::optional<double>* value,
                      const std::vector<BoundCheck>& checks) {
  const MetricInfo info = DescribeMetric(metric);
  std::string bounds, results;
  for (const BoundCheck& c : checks) {
    if (c.metric != metric) continue;
    if (!bounds.empty()) bounds += "<br>", results += "<br>";
    bounds += fmt::format("{} {}", c.lower ? "&ge;" : "&le;", FormatMetricValue(c.bound));
    results += c.pass ? "<span class=\"pass\">pass</span>" : "<span class=\"fail\">FAIL</span>";
  }
  const std::string unit = info.unit.empty() ? "" : " <span class=\"unit\">" + EscapeHtml(info.unit) + "</span>";
  return fmt::format(
      "<tr title=\"{}\"><td>{} <span class=\"key\">{}</span></td><td class=\"num\">{}{}</td>"
      "<td class=\"num\">{}</td><td>{}</td></tr>\n",
      EscapeHtml(info.meaning), EscapeHtml(info.name), EscapeHtml(metric),
      value != nullptr ? FormatMetricValue(*value) : "missing", unit, bounds, results);
}

std::string FigureHtml(const ReportFigure& figure, const char* css_class) {
  std::string html = fmt::format(
      "<figure class=\"{}\"><img class=\"zoomable\" alt=\"{}\" title=\"click: full resolution\" "
      "src=\"data:image/png;base64,",
      css_class, EscapeHtml(figure.heading));
  html += Base64Encode(figure.png);
  html += "\">";
  if (!figure.caption.empty()) {
    html += fmt::format("<figcaption><b>{}.</b> {}</figcaption>", EscapeHtml(figure.heading),
                        EscapeHtml(figure.caption));
  }
  return html + "</figure>\n";
}

}  // namespace

const char* ReportCss() {
  return R"(
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; margin: 8px 16px;
       color: #222; line-height: 1.35; }
header { display: flex; align-items: baseline; gap: 1em; flex-wrap: wrap; }
h1 { font-size: 1.25em; margin: 0; }
header .sub { color: #666; font-size: 0.9em; }
h2 { font-size: 1.1em; margin-top: 1.4em; border-bottom: 1px solid #ddd; }
.verdict { margin: 6px 0 8px 0; padding: 6px 12px; border-radius: 4px; border-left: 8px solid; }
.verdict .headline { font-size: 1.3em; font-weight: bold; }
.verdict .line { font-size: 0.92em; }
.verdict.pass { background: #eaf6ec; border-color: #1a7f37; }
.verdict.fail { background: #fff4e5; border-color: #d4760a; }
.verdict.lost { background: #fdeaea; border-color: #cf222e; }
.pair { display: flex; gap: 10px; width: 100%; }
.pair figure { flex: 1 1 0; margin: 0; min-width: 0; text-align: center; }
.pair img { max-width: 100%; max-height: calc(100vh - 215px); border: 1px solid #ddd;
            cursor: zoom-in; }
figure.wide { margin: 0.5em 0; }
figure.wide img { max-width: 100%; border: 1px solid #ddd; cursor: zoom-in; }
figcaption { color: #555; font-size: 0.85em; text-align: left; }
table.metrics { border-collapse: collapse; margin-top: 0.5em; font-size: 0.92em; }
table.metrics th, table.metrics td { border: 1px solid #ccc; padding: 0.2em 0.7em; }
table.metrics th { background: #f2f2f2; text-align: left; }
table.metrics tr.group th { background: #e4e9f0; text-transform: capitalize; }
table.metrics td.num { text-align: right; font-variant-numeric: tabular-nums; }
.key { color: #888; font-size: 0.8em; font-family: monospace; }
.unit { color: #666; }
.pass { color: #1a7f37; font-weight: bold; }
.fail { color: #cf222e; font-weight: bold; }
.facts td { padding: 0 1em 0 0; color: #555; font-size: 0.9em; }
#zoom { display: none; position: fixed; inset: 0; background: rgba(0,0,0,0.85); overflow: auto;
        cursor: zoom-out; z-index: 10; }
#zoom img { display: block; margin: 10px auto; background: #fff; }
)";
}

namespace {

// Clicking a picture shows it at its own resolution over the page; a click closes it.
constexpr const char* kScript = R"(
document.querySelectorAll('img.zoomable').forEach(function (img) {
  img.addEventListener('click', function () {
    var zoom = document.getElementById('zoom');
    zoom.firstChild.src = img.src;
    zoom.style.display = 'block';
  });
});
document.getElementById('zoom').addEventListener('click', function () {
  this.style.display = 'none';
});
)";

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
  const Verdict verdict =
      MakeVerdict(checks, inputs.health ? &*inputs.health : nullptr, inputs.levels);
  const char* verdict_class = verdict.status == VerdictStatus::kLost   ? "lost"
                              : verdict.status == VerdictStatus::kFail ? "fail"
                                                                       : "pass";
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n",
                      EscapeHtml(inputs.title + (inputs.scenario_name.empty()
                                                 ? std::string()
                                                 : ": " + inputs.scenario_name)),
                      ReportCss());
  html += fmt::format("<header><h1>{}{}</h1>", EscapeHtml(inputs.title),
                      inputs.scenario_name.empty() ? "" : ": " + EscapeHtml(inputs.scenario_name));
  std::string sub;
  for (const auto& [name, value] : inputs.facts) {
    if (name != "seed" && name != "simulated") continue;
    sub += (sub.empty() ? "" : " &middot; ") + EscapeHtml(name + " " + value);
  }
  html += fmt::format("<span class=\"sub\">{}</span></header>\n", sub);
  html += fmt::format(
      "<div class=\"verdict {}\"><div class=\"headline\">{}</div><div class=\"line\">{}</div>"
      "<div class=\"line\">{}</div></div>\n",
      verdict_class, EscapeHtml(verdict.headline), EscapeHtml(verdict.track), EscapeHtml(verdict.bounds));
  if (!inputs.main_figures.empty()) {
    html += "<div class=\"pair\">\n";
    for (const ReportFigure& figure : inputs.main_figures) html += FigureHtml(figure, "main");
    html += "</div>\n";
  }

  html += "<h2>Metrics</h2>\n<table class=\"metrics\">\n";
  html += "<tr><th>metric (hover: meaning)</th><th>value</th><th>bound</th><th>result</th></tr>\n";
  std::set<std::string> shown;
  std::string group;
  for (const MetricEntry& m : GroupMetrics(inputs.metrics)) {
    const std::string g = DescribeMetric(m.first).group;
    if (g != group) html += fmt::format("<tr class=\"group\"><th colspan=\"4\">{}</th></tr>\n", g);
    group = g;
    html += MetricRow(m.first, &m.second, checks);
    shown.insert(m.first);
  }
  bool missing_header = false;
  for (const BoundCheck& c : checks) {  // bounds on metrics that were not computed
    if (shown.count(c.metric) != 0) continue;
    if (!missing_header) {
      html += "<tr class=\"group\"><th colspan=\"4\">bounds on metrics not computed</th></tr>\n";
      missing_header = true;
    }
    html += MetricRow(c.metric, nullptr, checks);
    shown.insert(c.metric);
  }
  html += "</table>\n";

  for (const ReportFigure& figure : inputs.figures) {
    html += fmt::format("<h2>{}</h2>\n", EscapeHtml(figure.heading)) + FigureHtml(figure, "wide");
  }
  if (!inputs.animation_file.empty()) {
    html += fmt::format(
        "<h2>Animation</h2>\n<figure class=\"wide\"><img class=\"zoomable\" alt=\"animation\" "
        "src=\"{}\"><figcaption>The run replayed (<a href=\"{}\">{}</a>, an animated PNG "
        "beside this report).</figcaption></figure>\n",
        EscapeHtml(inputs.animation_file), EscapeHtml(inputs.animation_file), EscapeHtml(inputs.animation_file));
  }
  if (!inputs.facts.empty()) {
    html += "<h2>Run</h2>\n<table class=\"facts\">\n";
    for (const auto& [name, value] : inputs.facts) {
      html += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", EscapeHtml(name), EscapeHtml(value));
    }
    html += "</table>\n";
  }
  html += "<div id=\"zoom\"><img alt=\"full resolution\"></div>\n";
  html += fmt::format("<script>{}</script>\n</body>\n</html>\n", kScript);
  return html;
}

void WriteReportHtml(const std::filesystem::path& path, const ReportInputs& inputs) {
  WriteFileAtomically(path, RenderReportHtml(inputs));
}

void WriteReportFiles(const std::filesystem::path& dir, const ReportInputs& inputs) {
  std::vector<const ReportFigure*> all;
  for (const ReportFigure& figure : inputs.main_figures) all.push_back(&figure);
  for (const ReportFigure& figure : inputs.figures) all.push_back(&figure);
  for (const ReportFigure* f : all) {
    const ReportFigure& figure = *f;
    if (figure.file_name.empty()) continue;
    WriteFileAtomically(
        dir / figure.file_name,
        std::string_view(reinterpret_cast<const char*>(figure.png.data()), figure.png.size()),
        true);
  }
  WriteReportHtml(dir / "report.html", inputs);
}

}  // namespace dpslam::report
