#include "cli/eval_report.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <sstream>

#include "dpslam/error.hpp"

namespace dpslam::cli {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<Point2> Positions(const Trajectory& trajectory) {
  std::vector<Point2> points;
  points.reserve(trajectory.size());
  for (const StampedPose& p : trajectory) points.push_back({p.pose.x, p.pose.y});
  return points;
}

}  // namespace

std::vector<report::EventMark> ReadEventsCsv(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw InputError(file, 0, "", "cannot open");
  std::string line;
  int line_number = 0;
  int time_column = -1, kind_column = -1;
  std::vector<report::EventMark> events;
  while (std::getline(in, line)) {
    ++line_number;
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    const std::vector<std::string> fields = SplitCsv(line);
    if (time_column < 0) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (Trim(fields[i]) == "time_s") time_column = static_cast<int>(i);
        if (Trim(fields[i]) == "kind") kind_column = static_cast<int>(i);
      }
      if (time_column < 0) throw InputError(file, line_number, "time_s", "header lacks the column");
      if (kind_column < 0) throw InputError(file, line_number, "kind", "header lacks the column");
      continue;
    }
    if (static_cast<int>(fields.size()) <= std::max(time_column, kind_column)) {
      throw InputError(file, line_number, "", "too few columns");
    }
    const std::string time_text = Trim(fields[time_column]);
    report::EventMark event;
    const auto [end, error] =
        std::from_chars(time_text.data(), time_text.data() + time_text.size(), event.time_s);
    if (error != std::errc() || end != time_text.data() + time_text.size()) {
      throw InputError(file, line_number, "time_s", "'" + time_text + "' is not a number");
    }
    event.kind = Trim(fields[kind_column]);
    events.push_back(event);
  }
  return events;
}

report::ReportInputs MakeRunReport(const EvalResult& result, const RunReportOptions& options) {
  report::ReportInputs inputs;
  inputs.scenario_name = options.scenario_name;
  inputs.facts = options.facts;
  inputs.metrics = result.metrics;
  inputs.expect = options.expect;

  if (!options.map_png.empty()) {
    inputs.figures.push_back({"Estimated map", "The map of the best particle with its trajectory.",
                              options.map_png, {"crispness_m"}, ""});
    if (!result.Get("crispness_m")) inputs.figures.back().metric_keys.clear();
  }
  if (result.estimate_map && result.truth_map) {
    std::vector<report::PlotPath> paths;
    if (!result.estimate.empty()) {
      // The estimate moved into the truth frame, as the map is.
      report::PlotPath path{"estimate (aligned)", {}, report::kEstimateColour, 1};
      for (const StampedPose& p : result.estimate) {
        path.points_m.push_back(result.map_alignment * Point2{p.pose.x, p.pose.y});
      }
      paths.push_back(std::move(path));
    }
    inputs.figures.push_back(
        {"Map over ground truth",
         "Estimated occupied cells (red) over the true walls (blue), black where they agree, "
         "after the least-squares SE(2) alignment of the trajectories.",
         report::DrawMapOverTruthPng(*result.estimate_map, *result.truth_map,
                                     result.map_alignment, paths),
         {"map_precision", "map_recall", "map_f1", "map_ghost_share"},
         "map_over_truth.png"});
  }
  std::vector<report::PlotPath> trajectories;
  if (!result.truth.empty()) {
    trajectories.push_back({"truth", Positions(result.truth), report::kTruthColour});
  }
  if (!result.odometry.empty()) {
    trajectories.push_back({"odometry", Positions(result.odometry), report::kOdometryColour});
  }
  if (!result.estimate.empty()) {
    trajectories.push_back({"estimate", Positions(result.estimate), report::kEstimateColour});
  }
  if (!trajectories.empty()) {
    inputs.figures.push_back(
        {"Trajectories", "Raw, in the map frame (the filter starts at the true start pose).",
         report::DrawTrajectoriesPng(trajectories, "Trajectories"),
         {"ate_rmse_m", "ate_max_m", "ate_aligned_rmse_m", "odometry_ate_rmse_m",
          "loop_closure_error_mean_m", "loop_closure_error_max_m", "relations_trans_mean_m",
          "relations_rot_mean_deg"},
         "trajectories.png"});
    std::erase_if(inputs.figures.back().metric_keys, [&](const std::string& key) {
      return std::none_of(result.metrics.begin(), result.metrics.end(),
                          [&](const report::MetricEntry& m) { return m.first == key; });
    });
  }
  if (!result.estimate_errors.empty()) {
    std::vector<report::ErrorSeries> series;
    if (!result.odometry_errors.empty()) {
      series.push_back({"odometry", result.odometry_errors, report::kOdometryColour});
    }
    series.push_back({"estimate", result.estimate_errors, report::kEstimateColour});
    inputs.figures.push_back(
        {"Error over time",
         "Position and heading error against the truth; dashed lines mark the injected rare "
         "events.",
         report::DrawErrorOverTimePng(series, options.events, "Error over time"),
         {"ate_rmse_m", "ate_heading_rmse_deg", "drift_per_100m_slam", "drift_per_100m_odometry",
          "final_error_m"},
         "errors.png"});
  }
  return inputs;
}

}  // namespace dpslam::cli
