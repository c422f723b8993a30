#include "cli/eval_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"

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

dpeval::TrackHealth AssessRun(const EvalResult& result, const report::FilterRun& run) {
  return dpeval::AssessTrackHealth(run.levels, result.estimate_errors);
}

void AddTrackMetrics(std::vector<report::MetricEntry>& metrics, const dpeval::TrackHealth& health) {
  metrics.emplace_back("track_lost", health.lost ? 1.0 : 0.0);
  metrics.emplace_back("track_lost_at_s", health.lost_at_s);
  metrics.emplace_back("track_collapses_count", static_cast<double>(health.episodes.size()));
}

std::string TrackHealthJson(const dpeval::TrackHealth& health,
                            const std::vector<dpeval::FilterLevel>& levels) {
  return report::TrackHealthToJson(health, levels).dump(2) + "\n";
}

void WriteRunAnimation(const std::filesystem::path& log_path, const Trajectory& estimate,
                       const Trajectory& truth, const std::vector<report::ParticleFrame>& particles,
                       const std::vector<report::EventMark>& events,
                       std::optional<double> lost_at_s, const std::filesystem::path& png_path) {
  report::AnimationInputs in;
  std::unique_ptr<LogReader> reader = OpenLog(log_path);
  while (std::optional<LaserScan> scan = NextScan(*reader)) in.scans.push_back(std::move(*scan));
  if (in.scans.size() != estimate.size()) {
    throw InputError(log_path.string(), 0, "",
                     fmt::format("{} scans but the trajectory has {} poses", in.scans.size(),
                                 estimate.size()));
  }
  for (const StampedPose& p : estimate) {
    in.estimate.push_back(p.pose);
    in.scan_times_s.push_back(p.timestamp_s);
  }
  for (const StampedPose& p : estimate) {
    const std::optional<Pose2> pose = dpeval::PoseAt(truth, p.timestamp_s, 1e-3);
    if (!pose) break;
    in.truth.push_back(*pose);
  }
  if (in.truth.size() != in.scans.size()) in.truth.clear();
  in.particles = particles;
  in.events = events;
  in.lost_at_s = lost_at_s;
  report::WritePngFile(png_path, report::DrawAnimationApng(in));
}

namespace {

// The events at the truth's position at their time, and the loss there too.
std::vector<report::PlacedMark> PlaceMarks(const EvalResult& result,
                                           const RunReportOptions& options,
                                           const Pose2& frame_T_truth) {
  std::vector<report::PlacedMark> marks;
  if (result.truth.empty()) return marks;
  auto place = [&](double t, const std::string& kind) {
    if (const std::optional<Pose2> pose = dpeval::PoseAt(result.truth, t, 1e-3)) {
      marks.push_back({frame_T_truth * Point2{pose->x, pose->y}, kind});
    }
  };
  for (const report::EventMark& e : options.events) place(e.time_s, e.kind);
  if (options.health && options.health->lost_at_s) place(*options.health->lost_at_s, "lost");
  return marks;
}

report::TimeMarks MakeTimeMarks(const EvalResult& result, const RunReportOptions& options,
                                std::optional<std::size_t> level) {
  report::TimeMarks marks;
  marks.events = options.events;
  marks.origin_s = result.estimate.empty() ? 0.0 : result.estimate.front().timestamp_s;
  if (options.health) {
    for (const dpeval::CollapseEpisode& e : options.health->episodes) {
      if (!level || e.level == *level) marks.collapses_s.emplace_back(e.start_time_s, e.end_time_s);
    }
    marks.lost_at_s = options.health->lost_at_s;
  }
  return marks;
}

report::TimeSeries ErrorSeries(const std::string& label,
                               const std::vector<dpeval::PoseErrorSample>& samples,
                               report::Rgb colour, bool heading) {
  report::TimeSeries s{label, {}, {}, colour, 2};
  for (const dpeval::PoseErrorSample& e : samples) {
    s.t_s.push_back(e.timestamp_s);
    s.values.push_back(heading ? e.heading_error_rad * 180.0 / std::numbers::pi
                               : e.position_error_m);
  }
  return s;
}

// The filter's statistics of one level over time, in six panels.
std::vector<std::uint8_t> DrawFilterLevel(const dpeval::FilterLevel& level,
                                          const report::TimeMarks& marks,
                                          const std::string& title) {
  auto series = [&](const std::string& label, report::Rgb colour, auto&& value) {
    report::TimeSeries s{label, {}, {}, colour, 2};
    for (const dpeval::FilterIteration& it : level.iterations) {
      if (it.proposals == 0) continue;  // the level's initialisation
      s.t_s.push_back(it.time_s);
      s.values.push_back(static_cast<double>(value(it)));
    }
    return s;
  };
  using It = dpeval::FilterIteration;
  std::vector<report::TimePanel> panels = {
      {fmt::format("distinct particles kept (P = {})", level.particles),
       {series("distinct particles", {44, 160, 44}, [](const It& i) { return i.kept_distinct; })}},
      {"proposals and survivors (log)",
       {series("proposals", {127, 127, 127}, [](const It& i) { return i.proposals; }),
        series("after cheap passes", {255, 127, 14}, [](const It& i) { return i.after_cheap; }),
        series("after full passes", {31, 119, 180}, [](const It& i) { return i.after_full; }),
        series("recovery proposals", {148, 103, 189},
               [](const It& i) { return i.recovery_proposals; })},
       true},
      {"best log weight",
       {series("best log weight", {214, 39, 40}, [](const It& i) { return i.best_log_weight; })}},
      {"ancestry nodes",
       {series("ancestry nodes", {140, 86, 75}, [](const It& i) { return i.ancestry_nodes; })}},
      {"grid entries",
       {series("grid entries", {23, 190, 207}, [](const It& i) { return i.grid_entries; })}},
      {"ms per iteration", {series("ms", {90, 90, 90}, [](const It& i) { return i.ms; })}},
  };
  return report::DrawTimePanelsPng(panels, marks, title, {1300, 1100});
}

// The learned motion model over time (run.json's motion updates; the start at the first
// scan's time): the travel and turn means as their change from the odometry in percent in one
// panel, the travel and turn deviations per unit and the turn floor in another. An update at
// processed scan k is drawn at the time of the scan level's k-th iteration.
std::vector<std::uint8_t> DrawMotionModel(const report::MotionModelRun& motion,
                                          const dpeval::FilterLevel& scan_level,
                                          const report::TimeMarks& marks) {
  auto time_of_step = [&](std::size_t step) {
    if (scan_level.iterations.empty()) return static_cast<double>(step);
    return scan_level.iterations[std::min(step, scan_level.iterations.size() - 1)].time_s;
  };
  // `key`'s value at the start and after each update, as (value - offset) x scale.
  auto series = [&](const char* key, const std::string& label, report::Rgb colour,
                    double offset = 0.0, double scale = 1.0) {
    report::TimeSeries s{label, {}, {}, colour, 2};
    auto add = [&](double t, const report::MotionModelRun::Numbers& numbers) {
      const auto it = numbers.find(key);
      if (it == numbers.end()) return;
      s.t_s.push_back(t);
      s.values.push_back((it->second - offset) * scale);
    };
    add(time_of_step(0), motion.start);
    for (const report::MotionModelRun::Update& u : motion.updates) add(time_of_step(u.step), u.model);
    return s;
  };
  const std::vector<report::TimePanel> panels = {
      {"means: change from the odometry [%]",
       {series("mean_d_d", "travel (mean_d_d - 1)", {31, 119, 180}, 1.0, 100.0),
        series("mean_t_t", "turn (mean_t_t - 1)", {214, 39, 40}, 1.0, 100.0)}},
      {"deviations",
       {series("sigma_d_d", "travel per travel (sigma_d_d)", {44, 160, 44}),
        series("sigma_t_t", "turn per turn (sigma_t_t)", {255, 127, 14}),
        series("min_sigma_t_rad", "turn floor [rad] (min_sigma_t_rad)", {148, 103, 189})}},
  };
  return report::DrawTimePanelsPng(panels, marks, "The motion model as it learned", {1300, 600});
}

}  // namespace

report::ReportInputs MakeRunReport(const EvalResult& result, const RunReportOptions& options) {
  report::ReportInputs inputs;
  inputs.scenario_name = options.scenario_name;
  inputs.facts = options.facts;
  inputs.metrics = result.metrics;
  inputs.expect = options.expect;
  inputs.health = options.health;
  if (options.filter_run) inputs.levels = options.filter_run->levels;
  inputs.animation_file = options.animation_file;

  if (result.estimate_map && result.truth_map) {
    std::vector<report::PlotPath> paths;
    if (!result.truth.empty()) {
      paths.push_back({"truth", Positions(result.truth), report::kTruthColour, 3});
    }
    if (!result.estimate.empty()) {
      // The estimate moved into the truth frame, as the map is.
      report::PlotPath path{"estimate (aligned)", {}, report::kEstimateColour, 1};
      for (const StampedPose& p : result.estimate) {
        path.points_m.push_back(result.map_alignment * Point2{p.pose.x, p.pose.y});
      }
      paths.push_back(std::move(path));
    }
    inputs.main_figures.push_back(
        {"Map over ground truth",
         "Estimated walls (red) over the true walls (blue), black where they agree, after the "
         "least-squares SE(2) alignment of the trajectories; rare events where the truth was.",
         report::DrawMapOverTruthPng(*result.estimate_map, *result.truth_map,
                                     result.map_alignment, paths,
                                     PlaceMarks(result, options, Pose2{}), 1100),
         "map_over_truth.png"});
  }
  std::vector<report::PlotPath> trajectories;
  if (!result.truth.empty()) {
    trajectories.push_back(
        {"truth", Positions(result.truth), report::kTruthColour, report::kTruthThickness});
  }
  if (!result.odometry.empty()) {
    trajectories.push_back({"odometry", Positions(result.odometry), report::kOdometryColour});
  }
  if (!result.estimate.empty()) {
    trajectories.push_back({"estimate", Positions(result.estimate), report::kEstimateColour});
  }
  if (!trajectories.empty()) {
    inputs.main_figures.push_back(
        {"Trajectories",
         "Raw, in the map frame (the filter starts at the true start pose); the truth wide and "
         "grey under the others.",
         report::DrawTrajectoriesPng(trajectories, PlaceMarks(result, options, Pose2{}),
                                     "Trajectories", {1000, 1000}),
         "trajectories.png"});
  }
  if (!result.estimate_errors.empty()) {
    std::vector<report::TimePanel> panels;
    panels.push_back({"estimate position error [m]",
                      {ErrorSeries("estimate", result.estimate_errors, report::kEstimateColour,
                                   false)}});
    std::vector<report::TimeSeries> heading;
    if (!result.odometry_errors.empty()) {
      panels.push_back({"odometry position error [m]",
                        {ErrorSeries("odometry", result.odometry_errors, report::kOdometryColour,
                                     false)}});
      heading.push_back(
          ErrorSeries("odometry", result.odometry_errors, report::kOdometryColour, true));
    }
    heading.push_back(
        ErrorSeries("estimate", result.estimate_errors, report::kEstimateColour, true));
    panels.push_back({"heading error [deg]", heading});
    inputs.figures.push_back(
        {"Error over time",
         "Position error of the estimate and of raw odometry against the truth, each on its own "
         "axis, and the signed heading error; dashed lines mark the rare events, shading the "
         "collapses of the scan match, the red line the loss.",
         report::DrawTimePanelsPng(panels, MakeTimeMarks(result, options, std::nullopt),
                                   "Error over time", {1300, 760}),
         "errors.png"});
  }
  if (options.filter_run) {
    const auto& levels = options.filter_run->levels;
    for (std::size_t l = 0; l < levels.size(); ++l) {
      const bool several = levels.size() > 1;
      const std::string heading =
          several ? fmt::format("The filter over time, {} level", levels[l].name)
                  : std::string("The filter over time");
      inputs.figures.push_back(
          {heading,
           "From run.json, one point per iteration: distinct particles kept, the proposals and "
           "how many survived the cheap and the full culling passes (log axis), recovery "
           "proposals, the best log weight, the ancestry tree's nodes, the grid's observation "
           "entries and the wall time per iteration.",
           DrawFilterLevel(levels[l], MakeTimeMarks(result, options, l), heading),
           several ? "filter_" + levels[l].name + ".png" : "filter.png"});
    }
  }
  if (options.filter_run && options.filter_run->laser_sigma_m) {
    inputs.facts.emplace_back("laser sigma", fmt::format("{:.3f} m ({})",
                                                         *options.filter_run->laser_sigma_m,
                                                         options.filter_run->laser_sigma_source));
  }
  if (options.filter_run && options.filter_run->motion) {
    const report::MotionModelRun& motion = *options.filter_run->motion;
    inputs.facts.emplace_back("motion model", report::MotionModelSummary(motion));
    if (motion.learn && !motion.updates.empty() && !options.filter_run->levels.empty()) {
      inputs.figures.push_back(
          {"The motion model over time",
           "From run.json's motion: how far the model's travel and turn means stand from the "
           "odometry as read (0 %: the odometry taken as it is) and its deviations, at the start "
           "and after every update of the learner, which refits them to the motion the best "
           "lineage chose; with more than one pass, the last point is the model refitted to "
           "the whole path of the pass before, which the last pass used.",
           DrawMotionModel(motion, options.filter_run->levels.front(),
                           MakeTimeMarks(result, options, 0)),
           "motion_model.png"});
    }
  }
  if (!options.map_png.empty()) {
    inputs.figures.push_back({"Estimated map", "map.png: the best particle's map with its path.",
                              options.map_png, ""});
  }
  return inputs;
}

}  // namespace dpslam::cli
