#include "cli/eval_job.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>

#include "cli/map_yaml.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"

namespace dpslam::cli {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::optional<double> Count(std::size_t n) { return static_cast<double>(n); }

// Keys whose values are counts, printed and written as integers.
bool IsCountKey(const std::string& key) {
  for (const char* suffix : {"_count", "_unmatched", "_skipped", "_endpoints"}) {
    const std::string s(suffix);
    if (key.size() >= s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0) {
      return true;
    }
  }
  return false;
}

std::vector<LaserScan> ReadScans(const std::filesystem::path& log_path, const LogReadOptions& read,
                                 std::uint64_t max_bytes) {
  std::unique_ptr<LogReader> reader = OpenLog(log_path, read);
  std::vector<LaserScan> scans;
  double bytes = 0.0;
  while (std::optional<LaserScan> scan = NextScan(*reader)) {
    bytes += static_cast<double>(sizeof(LaserScan) + 8 * scan->ranges_m.size());
    if (bytes > static_cast<double>(max_bytes)) {
      throw InputError(log_path.string(), reader->line_number(), "",
                       MemoryBudgetError("the log's scans", bytes, max_bytes).what());
    }
    scans.push_back(std::move(*scan));
  }
  return scans;
}

// The scans that `trajectory` has a pose for at their timestamp (or index, for logs without
// timestamps: the trajectory is then stamped with scan indices), with those poses; counts the
// others in `scans_without_pose`.
struct PosedScans {
  std::vector<LaserScan> scans;
  std::vector<Pose2> poses;
};
PosedScans PoseScans(const std::vector<LaserScan>& scans, const Trajectory& trajectory,
                     std::size_t& scans_without_pose) {
  PosedScans posed;
  for (const LaserScan& scan : scans) {
    const std::optional<Pose2> pose = dpeval::PoseAt(trajectory, scan.stamp.ipc_timestamp_s);
    if (!pose) {
      ++scans_without_pose;
      continue;
    }
    posed.scans.push_back(scan);
    posed.poses.push_back(*pose);
  }
  return posed;
}

// The metrics being filled: only names of MetricNames(), written out in its order.
class MetricSheet {
 public:
  void Set(const std::string& key, std::optional<double> value) {
    const auto& names = MetricNames();
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      throw std::logic_error("metric '" + key + "' is missing from MetricNames()");
    }
    values_[key] = value;
  }
  std::vector<report::MetricEntry> InOrder() const {
    std::vector<report::MetricEntry> entries;
    for (const std::string& name : MetricNames()) {
      if (const auto it = values_.find(name); it != values_.end()) entries.emplace_back(*it);
    }
    return entries;
  }

 private:
  std::map<std::string, std::optional<double>> values_;
};

// Refuses, or (with --partial) warns about, an input that cannot be scored.
class Refusals {
 public:
  Refusals(bool partial, EvalResult& result) : partial_(partial), result_(result) {}
  void Check(bool ok, const std::filesystem::path& file, const std::string& message) {
    if (ok) return;
    if (!partial_)
      throw InputError(file.string(), 0, "", message + " (--partial scores what can be)");
    result_.warnings.push_back(file.string() + ": " + message);
  }

 private:
  bool partial_;
  EvalResult& result_;
};

std::string TimeSpan(const Trajectory& t) {
  if (t.empty()) return "no poses";
  return fmt::format("{:.6f} to {:.6f} s", t.front().timestamp_s, t.back().timestamp_s);
}

void ReadInputs(const EvalJobOptions& options, EvalResult& result, Refusals& refuse) {
  result.estimate = ReadTum(options.estimate_path);
  refuse.Check(
      result.estimate.size() >= 2, options.estimate_path,
      fmt::format("the estimate has {} poses; scoring needs at least 2", result.estimate.size()));
  if (!options.truth_path.empty()) {
    result.truth = ReadTum(options.truth_path);
    refuse.Check(
        result.truth.size() >= 2, options.truth_path,
        fmt::format("the truth has {} poses; scoring needs at least 2", result.truth.size()));
  }
  if (!options.odometry_path.empty()) result.odometry = ReadTum(options.odometry_path);
  if (!options.map_path.empty()) {
    result.estimate_map = LoadMapYaml(options.map_path, options.max_memory_bytes);
  }
  if (!options.truth_map_path.empty()) {
    result.truth_map = LoadMapYaml(options.truth_map_path, options.max_memory_bytes);
  }
}

// ATE (raw, aligned, heading), odometry ATE and the ratio of the two.
void TruthMetrics(const EvalJobOptions& options, EvalResult& result, Refusals& refuse,
                  MetricSheet& m) {
  result.matching = dpeval::MatchByTimestamp(result.estimate, result.truth);
  refuse.Check(!result.matching->pairs.empty(), options.estimate_path,
               "no truth pose lies within the estimate's time range (estimate " +
                   TimeSpan(result.estimate) + ", truth " + TimeSpan(result.truth) +
                   "): are both stamped alike?");
  if (!result.matching->pairs.empty() && result.matching->unmatched > 0) {
    result.warnings.push_back(fmt::format("{} truth poses lie outside the estimate's time range",
                                          result.matching->unmatched));
  }
  result.ate = dpeval::ComputeAte(*result.matching);
  result.map_alignment = result.ate->alignment;
  result.estimate_errors = dpeval::ErrorsOverTime(*result.matching);
  result.loop_closure = dpeval::ComputeLoopClosureError(*result.matching, options.loop_closure);
  result.drift = dpeval::ComputeDrift(*result.matching);
  if (!options.odometry_path.empty()) {
    result.odometry_matching = dpeval::MatchByTimestamp(result.odometry, result.truth);
    result.odometry_ate = dpeval::ComputeAte(*result.odometry_matching);
    result.odometry_drift = dpeval::ComputeDrift(*result.odometry_matching);
    result.odometry_errors = dpeval::ErrorsOverTime(*result.odometry_matching);
  }
  const dpeval::AteResult& ate = *result.ate;
  m.Set("ate_rmse_m", ate.rmse_m);
  m.Set("ate_max_m", ate.max_m);
  m.Set("ate_mean_m", ate.mean_m);
  m.Set("ate_aligned_rmse_m", ate.aligned_rmse_m);
  m.Set("ate_aligned_max_m", ate.aligned_max_m);
  m.Set("ate_heading_rmse_deg", ate.heading_rmse_deg);
  m.Set("ate_count", Count(ate.count));
  m.Set("ate_unmatched", Count(result.matching->unmatched));
  const auto& odometry = result.odometry_ate;
  m.Set("odometry_ate_rmse_m", odometry ? odometry->rmse_m : std::nullopt);
  m.Set("odometry_ate_max_m", odometry ? odometry->max_m : std::nullopt);
  m.Set("odometry_ate_aligned_rmse_m", odometry ? odometry->aligned_rmse_m : std::nullopt);
  // SLAM ATE RMSE over raw odometry's (issue 5: at most 1/3 in every scenario); null without
  // odometry or when odometry's error is zero.
  std::optional<double> ratio;
  if (odometry && odometry->rmse_m && ate.rmse_m && *odometry->rmse_m > 0.0) {
    ratio = *ate.rmse_m / *odometry->rmse_m;
  }
  m.Set("ate_ratio_to_odometry", ratio);
}

void RelationsMetrics(const EvalJobOptions& options, EvalResult& result, Refusals& refuse,
                      MetricSheet& m) {
  const std::vector<Relation> relations = ReadRelations(options.relations_path);
  result.relations = dpeval::ComputeRelationsError(result.estimate, relations);
  refuse.Check(result.relations->count > 0, options.relations_path,
               fmt::format("none of its {} relations lies within the estimate's time range "
                           "(estimate {})",
                           relations.size(), TimeSpan(result.estimate)));
  const dpeval::RelationsResult& r = *result.relations;
  m.Set("relations_trans_mean_m", r.trans_mean_m);
  m.Set("relations_trans_std_m", r.trans_std_m);
  m.Set("relations_rot_mean_deg", r.rot_mean_deg);
  m.Set("relations_rot_std_deg", r.rot_std_deg);
  m.Set("relations_count", Count(r.count));
  m.Set("relations_skipped", Count(r.skipped));
}

void LoopDriftAndAlignment(const EvalResult& result, MetricSheet& m) {
  const dpeval::LoopClosureResult& lc = *result.loop_closure;
  m.Set("loop_closure_error_mean_m", lc.trans_mean_m);
  m.Set("loop_closure_error_max_m", lc.trans_max_m);
  m.Set("loop_closure_rot_error_mean_deg", lc.rot_mean_deg);
  m.Set("loop_closure_rot_error_max_deg", lc.rot_max_deg);
  m.Set("loop_closure_count", Count(lc.events.size()));
  m.Set("drift_per_100m_odometry",
        result.odometry_drift ? result.odometry_drift->per_100m : std::nullopt);
  m.Set("drift_per_100m_slam", result.drift->per_100m);
  m.Set("final_error_m", result.drift->final_error_m);
  m.Set("distance_travelled_m", result.drift->distance_travelled_m);
  m.Set("alignment_x_m", result.map_alignment.x);
  m.Set("alignment_y_m", result.map_alignment.y);
  m.Set("alignment_yaw_deg", result.map_alignment.theta * kRadToDeg);
}

void MapMetrics(const EvalJobOptions& options, const std::vector<LaserScan>& scans,
                EvalResult& result, MetricSheet& m) {
  if (result.estimate_map && result.truth_map) {
    // Recall counts the true walls the laser saw: the log's endpoints placed by the truth.
    std::vector<Point2> seen_endpoints;
    if (!result.truth.empty() && !scans.empty()) {
      std::size_t without_truth = 0;
      const PosedScans truly = PoseScans(scans, result.truth, without_truth);
      seen_endpoints = dpeval::ScanEndpoints(truly.scans, truly.poses);
      if (without_truth > 0) {
        result.warnings.push_back(fmt::format(
            "{} scans of the log have no truth pose at their time (not used for map recall)",
            without_truth));
      }
    }
    if (seen_endpoints.empty()) {
      result.warnings.push_back(
          "map recall: without --log and --truth the walls the laser saw are taken to be "
          "those near the estimate's known cells");
    }
    result.map =
        dpeval::ComputeMapMetrics(*result.estimate_map, *result.truth_map, result.map_alignment,
                                  options.map_metrics, seen_endpoints);
  }
  const bool map = result.map.has_value();
  m.Set("map_precision", map ? result.map->precision : std::nullopt);
  m.Set("map_recall", map ? result.map->recall : std::nullopt);
  m.Set("map_f1", map ? result.map->f1 : std::nullopt);
  m.Set("map_ghost_share", map ? result.map->ghost_share : std::nullopt);
}

void CrispnessMetrics(const EvalJobOptions& options, const std::vector<LaserScan>& scans,
                      EvalResult& result, Refusals& refuse, MetricSheet& m) {
  std::size_t scans_without_pose = 0;
  const PosedScans estimated = PoseScans(scans, result.estimate, scans_without_pose);
  refuse.Check(!estimated.scans.empty(), options.log_path,
               fmt::format("none of its {} scans has an estimate pose at its time (estimate {})",
                           scans.size(), TimeSpan(result.estimate)));
  result.crispness =
      dpeval::ComputeCrispness(*result.estimate_map, estimated.scans, estimated.poses);
  if (scans_without_pose > 0) {
    result.warnings.push_back(fmt::format(
        "{} scans of the log have no estimate pose at their time (skipped)", scans_without_pose));
  }
  m.Set("crispness_m", result.crispness->mean_m);
  m.Set("crispness_median_m", result.crispness->median_m);
  m.Set("crispness_endpoints", Count(result.crispness->endpoints));
}

}  // namespace

const std::vector<std::string>& MetricNames() {
  static const std::vector<std::string> kNames = {"ate_rmse_m",
                                                  "ate_max_m",
                                                  "ate_mean_m",
                                                  "ate_aligned_rmse_m",
                                                  "ate_aligned_max_m",
                                                  "ate_heading_rmse_deg",
                                                  "ate_count",
                                                  "ate_unmatched",
                                                  "odometry_ate_rmse_m",
                                                  "odometry_ate_max_m",
                                                  "odometry_ate_aligned_rmse_m",
                                                  "ate_ratio_to_odometry",
                                                  "relations_trans_mean_m",
                                                  "relations_trans_std_m",
                                                  "relations_rot_mean_deg",
                                                  "relations_rot_std_deg",
                                                  "relations_count",
                                                  "relations_skipped",
                                                  "loop_closure_error_mean_m",
                                                  "loop_closure_error_max_m",
                                                  "loop_closure_rot_error_mean_deg",
                                                  "loop_closure_rot_error_max_deg",
                                                  "loop_closure_count",
                                                  "drift_per_100m_odometry",
                                                  "drift_per_100m_slam",
                                                  "final_error_m",
                                                  "distance_travelled_m",
                                                  "alignment_x_m",
                                                  "alignment_y_m",
                                                  "alignment_yaw_deg",
                                                  "map_precision",
                                                  "map_recall",
                                                  "map_f1",
                                                  "map_ghost_share",
                                                  "crispness_m",
                                                  "crispness_median_m",
                                                  "crispness_endpoints"};
  return kNames;
}

std::optional<double> EvalResult::Get(const std::string& key) const {
  for (const report::MetricEntry& m : metrics) {
    if (m.first == key) return m.second;
  }
  return std::nullopt;
}

std::string CheckEvalOptions(const EvalJobOptions& o) {
  if (o.estimate_path.empty()) return "--estimate is required";
  if (o.truth_path.empty() && o.relations_path.empty() && o.log_path.empty()) {
    return "give --truth or --relations (or --log with --map for crispness)";
  }
  if (!o.odometry_path.empty() && o.truth_path.empty()) return "--odometry needs --truth";
  if (!o.map_path.empty() && o.truth_map_path.empty() && o.log_path.empty()) {
    return "--map needs --truth-map (map metrics) or --log (crispness)";
  }
  if (!o.truth_map_path.empty() && o.map_path.empty()) return "--truth-map needs --map";
  if (!o.log_path.empty() && o.map_path.empty()) return "--log needs --map";
  return "";
}

EvalResult RunEval(const EvalJobOptions& options) {
  if (const std::string problem = CheckEvalOptions(options); !problem.empty()) {
    throw std::invalid_argument(problem);
  }
  EvalResult result;
  Refusals refuse(options.partial, result);
  MetricSheet m;
  ReadInputs(options, result, refuse);
  const bool have_truth = !options.truth_path.empty();
  if (have_truth) TruthMetrics(options, result, refuse, m);
  if (!options.relations_path.empty()) RelationsMetrics(options, result, refuse, m);
  if (have_truth) LoopDriftAndAlignment(result, m);
  std::vector<LaserScan> scans;
  if (!options.log_path.empty())
    scans = ReadScans(options.log_path, options.log_read, options.max_memory_bytes);
  if (have_truth || result.truth_map) MapMetrics(options, scans, result, m);
  if (!options.log_path.empty()) CrispnessMetrics(options, scans, result, refuse, m);
  result.metrics = m.InOrder();
  return result;
}

std::string FormatMetricsTable(const EvalResult& result) {
  std::string out;
  if (result.matching) {
    out +=
        fmt::format("matched {} truth poses ({} exact, {} interpolated), {} outside the estimate\n",
                    result.matching->pairs.size(), result.matching->exact,
                    result.matching->interpolated, result.matching->unmatched);
  }
  if (result.relations) {
    out += fmt::format("scored {} relations, {} outside the estimate\n", result.relations->count,
                       result.relations->skipped);
  }
  std::size_t width = 6;
  for (const report::MetricEntry& e : result.metrics) width = std::max(width, e.first.size());
  out += fmt::format("{:<{}}  {:>12}\n", "metric", width, "value");
  out += fmt::format("{:-<{}}  {:->12}\n", "", width, "");
  for (const report::MetricEntry& e : result.metrics) {
    std::string value = "n/a";
    if (e.second) {
      const double v = *e.second;
      value = IsCountKey(e.first) ? fmt::format("{:.0f}", v) : fmt::format("{:.4f}", v);
    }
    out += fmt::format("{:<{}}  {:>12}\n", e.first, width, value);
  }
  return out;
}

std::string MetricsToJson(const std::vector<report::MetricEntry>& metrics) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const report::MetricEntry& e : metrics) {
    if (e.second && std::isfinite(*e.second)) {
      if (IsCountKey(e.first)) {
        json[e.first] = static_cast<long long>(std::llround(*e.second));
      } else {
        json[e.first] = *e.second;
      }
    } else {
      json[e.first] = nullptr;
    }
  }
  return json.dump(2) + "\n";
}

}  // namespace dpslam::cli
