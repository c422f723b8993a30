#include "report/sweep_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "report/html_report.hpp"
#include "report/plot_canvas.hpp"

namespace dpslam::report {
namespace {

// The colour of the i-th variant, the same in every plot of the page.
cv::Scalar VariantColour(std::size_t i) {
  static constexpr Rgb kPalette[] = {{31, 119, 180}, {255, 127, 14},  {44, 160, 44},
                                     {214, 39, 40},  {148, 103, 189}, {140, 86, 75}};
  return Bgr(kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))]);
}

void DrawBox(cv::Mat& image, const Axes& axes, double centre, double half_width,
             const std::vector<double>& values, const cv::Scalar& colour) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double q1 = dpeval::Quantile(sorted, 0.25), q3 = dpeval::Quantile(sorted, 0.75);
  const double median = dpeval::Quantile(sorted, 0.5);
  const double reach = 1.5 * (q3 - q1);
  double low = q1, high = q3;
  for (double v : sorted) {
    if (v >= q1 - reach) low = std::min(low, v);
    if (v <= q3 + reach) high = std::max(high, v);
  }
  auto px = [&](double x, double y) { return axes.Fixed(x, y); };
  const cv::Point top_left = px(centre - half_width, q3),
                  bottom_right = px(centre + half_width, q1);
  cv::Mat fill = image.clone();
  cv::rectangle(fill, top_left, bottom_right, colour, cv::FILLED, cv::LINE_AA, 4);
  cv::addWeighted(fill, 0.25, image, 0.75, 0.0, image);
  cv::rectangle(image, top_left, bottom_right, colour, 2, cv::LINE_AA, 4);
  cv::line(image, px(centre - half_width, median), px(centre + half_width, median), colour, 3,
           cv::LINE_AA, 4);
  cv::line(image, px(centre, q3), px(centre, high), colour, 1, cv::LINE_AA, 4);
  cv::line(image, px(centre, q1), px(centre, low), colour, 1, cv::LINE_AA, 4);
  for (double y : {low, high}) {
    cv::line(image, px(centre - half_width / 2, y), px(centre + half_width / 2, y), colour, 1,
             cv::LINE_AA, 4);
  }
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double v = sorted[i];
    // Spread the dots a little sideways, in a fixed pattern, so that equal values stay visible.
    const double offset = half_width * 0.6 * (static_cast<double>(i % 5) / 2.0 - 1.0);
    if (v < low || v > high) {
      cv::circle(image, px(centre, v), 4 * 16, colour, 1, cv::LINE_AA, 4);
    } else {
      cv::circle(image, px(centre + offset, v), 2 * 16, kBlack, cv::FILLED, cv::LINE_AA, 4);
    }
  }
}

std::string Fixed(double v) { return FormatMetricValue(v); }

std::string PValue(double p) { return p < 0.001 ? "&lt; 0.001" : fmt::format("{:.3f}", p); }

std::string CellText(const std::optional<SweepCell>& cell) {
  if (!cell || cell->summary.count == 0) return "<td class=\"num\">n/a</td>";
  const dpeval::SampleSummary& s = cell->summary;
  std::string text = Fixed(s.mean);
  if (s.sd) text += " &plusmn; " + Fixed(*s.sd);
  std::string detail = fmt::format("median {}, {} to {}, n = {}", Fixed(s.median), Fixed(s.min),
                                   Fixed(s.max), s.count);
  std::string verdict;
  if (cell->bound) {
    const bool all = cell->within_bound == s.count;
    verdict = fmt::format("<br><span class=\"{}\">{}/{} {} {}</span>", all ? "pass" : "fail",
                          cell->within_bound, s.count, cell->lower_bound ? "&ge;" : "&le;",
                          Fixed(*cell->bound));
  }
  return fmt::format("<td class=\"num\" title=\"{}\">{}<br><small>{}</small>{}</td>", detail, text,
                     detail, verdict);
}

std::string ScenarioTable(const SweepScenario& s) {
  std::string html = "<table class=\"metrics\">\n<tr><th>metric</th>";
  for (const std::string& v : s.variants) html += "<th>" + EscapeHtml(v) + "</th>";
  html += "</tr>\n<tr><td>runs complete</td>";
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const bool all = s.finished[v] == s.runs[v];
    html += fmt::format("<td class=\"num\"><span class=\"{}\">{}/{}</span></td>",
                        all ? "pass" : "fail", s.finished[v], s.runs[v]);
  }
  html += "</tr>\n<tr><td>all bounds met</td>";
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const bool all = s.all_bounds_met[v] == s.finished[v];
    html += fmt::format("<td class=\"num\"><span class=\"{}\">{}/{}</span></td>",
                        all ? "pass" : "fail", s.all_bounds_met[v], s.finished[v]);
  }
  html += "</tr>\n";
  auto rows = [&](std::size_t from, std::size_t to) {
    std::string out;
    for (std::size_t m = from; m < to; ++m) {
      out += "<tr><td>" + EscapeHtml(s.metrics[m]) + "</td>";
      for (std::size_t v = 0; v < s.variants.size(); ++v) out += CellText(s.cells[m][v]);
      out += "</tr>\n";
    }
    return out;
  };
  html += rows(0, std::min(s.headline_metrics, s.metrics.size()));
  html += "</table>\n";
  if (s.headline_metrics < s.metrics.size()) {
    html +=
        "<details><summary>all metrics</summary>\n<table class=\"metrics\">\n<tr><th>metric</th>";
    for (const std::string& v : s.variants) html += "<th>" + EscapeHtml(v) + "</th>";
    html += "</tr>\n" + rows(s.headline_metrics, s.metrics.size()) + "</table>\n</details>\n";
  }
  return html;
}

std::string ComparisonSection(const SweepComparison& c) {
  std::string html = fmt::format(
      "<h3>{} against {} (paired over the same seeds)</h3>\n<table class=\"metrics\">\n"
      "<tr><th>metric</th><th>better</th><th>pairs</th><th>mean B &minus; A</th>"
      "<th>median B &minus; A</th><th>B better</th><th>sign test p</th><th>Wilcoxon p</th></tr>\n",
      EscapeHtml(c.b), EscapeHtml(c.a));
  for (const SweepPairedMetric& m : c.metrics) {
    const dpeval::PairedComparison& p = m.comparison;
    html += fmt::format(
        "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td><td class=\"num\">{}/{} ({:.0f} %)</td><td class=\"num\">{}</td>"
        "<td class=\"num\">{}</td></tr>\n",
        EscapeHtml(m.metric), m.higher_is_better ? "higher" : "lower", p.pairs,
        Fixed(p.mean_difference), Fixed(p.median_difference), p.b_better, p.pairs,
        100.0 * p.b_better_share, PValue(p.sign_test_p), PValue(p.wilcoxon_p));
  }
  html += "</table>\n";
  if (!c.metrics.empty() && !c.metrics.front().seeds.empty()) {
    html +=
        "<details><summary>per-seed differences B &minus; A</summary>\n"
        "<table class=\"metrics\">\n<tr><th>seed</th>";
    for (const SweepPairedMetric& m : c.metrics) html += "<th>" + EscapeHtml(m.metric) + "</th>";
    html += "</tr>\n";
    for (std::size_t i = 0; i < c.metrics.front().seeds.size(); ++i) {
      html += fmt::format("<tr><td class=\"num\">{}</td>", c.metrics.front().seeds[i]);
      for (const SweepPairedMetric& m : c.metrics) {
        html += fmt::format("<td class=\"num\">{}</td>",
                            i < m.differences.size() ? Fixed(m.differences[i]) : "n/a");
      }
      html += "</tr>\n";
    }
    html += "</table>\n</details>\n";
  }
  return html;
}

constexpr const char* kSweepCss = R"(
body { max-width: 1200px; }
table.metrics small { color: #666; }
.plots { display: flex; flex-wrap: wrap; gap: 0.5em; }
.plots img { border: 1px solid #ddd; width: 360px; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.85em; }
)";

}  // namespace

std::vector<std::uint8_t> DrawBoxPlotPng(const std::string& title, const std::string& y_title,
                                         const std::vector<BoxPlotGroup>& groups,
                                         std::optional<double> bound, PlotSize size) {
  cv::Mat image(size.height_px, size.width_px, CV_8UC3, kWhite);
  double y0 = std::numeric_limits<double>::infinity(), y1 = -y0;
  for (const BoxPlotGroup& g : groups) {
    for (double v : g.values) y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (bound) y0 = std::min(y0, *bound), y1 = std::max(y1, *bound);
  if (!std::isfinite(y0)) y0 = 0.0, y1 = 1.0;
  const double pad = y1 > y0 ? 0.08 * (y1 - y0) : std::max(1e-3, 0.05 * std::abs(y0));
  y0 -= pad, y1 += pad;
  const int left = 62, right = 12, top = 52, bottom = 36;
  const std::size_t n = std::max<std::size_t>(groups.size(), 1);
  const Axes axes{cv::Rect(left, top, size.width_px - left - right, size.height_px - top - bottom),
                  0.0, static_cast<double>(n), y0, y1};
  DrawYGrid(image, axes, y_title);
  if (bound) {
    const int v = static_cast<int>(std::lround(axes.ToPixel(0.0, *bound).y));
    for (int u = axes.area.x; u < axes.area.x + axes.area.width; u += 10) {
      cv::line(image, {u, v}, {std::min(u + 6, axes.area.x + axes.area.width), v},
               cv::Scalar(40, 40, 214), 1, cv::LINE_AA);
    }
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const double centre = static_cast<double>(i) + 0.5;
    if (!groups[i].values.empty()) {
      DrawBox(image, axes, centre, 0.28, groups[i].values, VariantColour(i));
    }
    const cv::Size s = TextSize(groups[i].label);
    const int u = static_cast<int>(std::lround(axes.ToPixel(centre, y0).x));
    Text(image, groups[i].label, {u - s.width / 2, axes.area.y + axes.area.height + s.height + 8});
  }
  Title(image, title);
  return EncodePng(image);
}

std::string RenderSweepHtml(const SweepReportInputs& inputs) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += fmt::format("<title>{}</title>\n<style>{}{}</style>\n</head>\n<body>\n",
                      EscapeHtml(inputs.title), ReportCss(), kSweepCss);
  html += fmt::format("<h1>{}</h1>\n<table class=\"facts\">\n", EscapeHtml(inputs.title));
  for (const auto& [name, value] : inputs.facts) {
    html += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", EscapeHtml(name), EscapeHtml(value));
  }
  html += "</table>\n";
  if (!inputs.failures.empty()) {
    html += fmt::format("<p class=\"verdict fail\">{} runs failed (listed at the end).</p>\n",
                        inputs.failures.size());
  }
  for (const SweepScenario& s : inputs.scenarios) {
    html += fmt::format("<h2>{}</h2>\n", EscapeHtml(s.name));
    html += ScenarioTable(s);
    html += "<div class=\"plots\">\n";
    for (const auto& [metric, png] : s.box_plots) {
      html += fmt::format("<img alt=\"{}\" src=\"data:image/png;base64,{}\">\n", EscapeHtml(metric),
                          Base64Encode(png));
    }
    html += "</div>\n";
    for (const SweepComparison& c : s.comparisons) html += ComparisonSection(c);
  }
  if (!inputs.failures.empty()) {
    html += "<h2>Failed runs</h2>\n";
    for (const SweepFailure& f : inputs.failures) {
      html += fmt::format("<h3>{}: {} (exit code {})</h3>\n<pre>{}</pre>\n", EscapeHtml(f.run_dir),
                          EscapeHtml(f.status), f.exit_code, EscapeHtml(f.stderr_tail));
    }
  }
  html += "</body>\n</html>\n";
  return html;
}

}  // namespace dpslam::report
