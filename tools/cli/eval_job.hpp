#pragma once
// The work of `dpslam eval` (DESIGN.md sections 2 and 6), callable from `dpslam run` as well:
// reads the inputs, computes every metric that applies and returns them as structs and as an
// ordered list of (key, value) for metrics.json and the printed table.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "dpeval/map_metrics.hpp"
#include "dpeval/trajectory_metrics.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "dpslam/memory_budget.hpp"
#include "dpslam/occupancy_image.hpp"
#include "report/html_report.hpp"

namespace dpslam::cli {

// Paths of the inputs; an empty path means "not given".
struct EvalJobOptions {
  std::filesystem::path estimate_path;   // TUM, required
  std::filesystem::path truth_path;      // TUM: ATE, loop closure, drift, map alignment
  std::filesystem::path relations_path;  // Kümmerle et al. relations: relations_* keys
  std::filesystem::path odometry_path;   // TUM: odometry ATE and drift (needs truth)
  std::filesystem::path map_path;        // map_server YAML of the estimated map
  std::filesystem::path truth_map_path;  // map_server YAML of the ground-truth raster
  std::filesystem::path log_path;        // the log the map was built from: crispness of the
                                         // map; with truth, the walls seen (map recall)
  dpeval::LoopClosureOptions loop_closure;
  dpeval::MapMetricsOptions map_metrics;
  // Score what can be scored instead of refusing an estimate or truth of fewer than two poses,
  // no time overlap, no relation or scan within the estimate's time (warnings instead).
  bool partial = false;
  LogReadOptions log_read;  // how to read log_path (ignore_timestamps)
  std::uint64_t max_memory_bytes = DefaultMemoryBudget();  // for the maps
};

struct EvalResult {
  // Flat metrics in a fixed order (the keys of metrics.json); nullopt is written as null.
  std::vector<report::MetricEntry> metrics;

  Trajectory estimate;
  Trajectory truth;                                   // empty without truth
  Trajectory odometry;                                // empty without odometry
  std::optional<dpeval::Matching> matching;           // estimate vs truth
  std::optional<dpeval::Matching> odometry_matching;  // odometry vs truth
  std::optional<dpeval::AteResult> ate;
  std::optional<dpeval::AteResult> odometry_ate;
  std::optional<dpeval::RelationsResult> relations;
  std::optional<dpeval::LoopClosureResult> loop_closure;
  std::optional<dpeval::DriftResult> drift;
  std::optional<dpeval::DriftResult> odometry_drift;
  std::vector<dpeval::PoseErrorSample> estimate_errors;  // raw error over time
  std::vector<dpeval::PoseErrorSample> odometry_errors;
  Pose2 map_alignment;  // truth_T_estimate used for the map metrics (the ATE alignment)
  std::optional<OccupancyImage> estimate_map;
  std::optional<OccupancyImage> truth_map;
  std::optional<dpeval::MapMetrics> map;
  std::optional<dpeval::CrispnessResult> crispness;
  std::vector<std::string> warnings;  // e.g. nothing matched by timestamp

  // The value of `key`, nullopt when absent or null.
  std::optional<double> Get(const std::string& key) const;
};

// Every metric key RunEval can produce, in the order of metrics.json (the one list: a scenario's
// `expect:` names are checked against it).
const std::vector<std::string>& MetricNames();

// Reads the inputs and computes the metrics. Inputs that cannot be scored (see
// EvalJobOptions::partial) are an InputError naming the file. Keys present: the truth group (ate_*,
// odometry_ate_*, loop_closure_*, drift_*, alignment_*, map_*) with a truth trajectory; the
// relations_* keys with relations; map_* also with a truth map alone (identity alignment);
// crispness_* with a log. Within a group a metric that cannot be computed is null. Throws
// InputError for unreadable inputs, std::invalid_argument for a combination that cannot be
// meant (see CheckEvalOptions).
EvalResult RunEval(const EvalJobOptions& options);

// Empty when the options can be meant, else what is wrong: no estimate; none of truth,
// relations or log; odometry without truth; a map without a truth map or log; a truth map
// without a map; a log without a map.
std::string CheckEvalOptions(const EvalJobOptions& options);

// A readable two-column table of the metrics with a line of matching counts on top.
std::string FormatMetricsTable(const EvalResult& result);

// The metrics as one flat JSON object in their order, null for missing values, 2-space indent.
std::string MetricsToJson(const std::vector<report::MetricEntry>& metrics);

}  // namespace dpslam::cli
