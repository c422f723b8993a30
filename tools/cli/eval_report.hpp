#pragma once
// The report half of `dpslam run` (DESIGN.md section 2, issue 15): turns an EvalResult, the
// filter's statistics (run.json), the simulator's rare events and the scenario's bounds into the
// verdict, the pictures and the report.html inputs.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/eval_job.hpp"
#include "report/animation.hpp"
#include "report/html_report.hpp"
#include "report/plots.hpp"
#include "report/run_stats.hpp"

namespace dpslam::cli {

// Reads the simulator's events.csv: a header naming at least the columns `time_s` and `kind`
// (others, such as magnitude, random and detail, are ignored; the last column may contain
// commas), then one row per event. Throws InputError with file, line and column for a missing
// column or a time that is not a number.
std::vector<report::EventMark> ReadEventsCsv(const std::filesystem::path& path);

struct RunReportOptions {
  std::string scenario_name;
  std::vector<std::pair<std::string, std::string>> facts;  // seed, paths, timing ...
  std::map<std::string, double> expect;                     // the scenario's `expect:` bounds
  std::vector<report::EventMark> events;  // marked on the maps, trajectories and time plots
  std::vector<std::uint8_t> map_png;      // map.png of `dpslam map`; empty: none
  std::optional<report::FilterRun> filter_run;  // run.json, iterations stamped; or none
  std::optional<dpeval::TrackHealth> health;    // AssessRun's result; or not assessed
  std::string animation_file;                   // beside report.html; or ""
};

// The lost-track detector over the filter's levels with the estimate's errors against the
// truth (none without truth: the filter's statistics alone).
dpeval::TrackHealth AssessRun(const EvalResult& result, const report::FilterRun& run);

// Appends track_lost (0 or 1), track_lost_at_s (null when held) and track_collapses_count.
void AddTrackMetrics(std::vector<report::MetricEntry>& metrics, const dpeval::TrackHealth& health);

// track_health.json: the detector's result with the truth (report::TrackHealthToJson).
// metrics.json stays a flat object of numbers (AddTrackMetrics), as `dpslam sweep` reads it.
std::string TrackHealthJson(const dpeval::TrackHealth& health,
                            const std::vector<dpeval::FilterLevel>& levels);

// Writes `png_path` (report::DrawAnimationApng, atomically): the scans of `log_path` at the
// poses of `estimate` (one per scan, as trajectory.tum), the truth (one pose per scan, or empty),
// the particles, the events and the loss. Throws InputError when the log and the trajectory
// disagree in length.
void WriteRunAnimation(const std::filesystem::path& log_path, const Trajectory& estimate,
                       const Trajectory& truth, const std::vector<report::ParticleFrame>& particles,
                       const std::vector<report::EventMark>& events,
                       std::optional<double> lost_at_s, const std::filesystem::path& png_path);

// The report inputs for `result`: the verdict (bounds and health), side by side at the top the
// map over the ground truth (when both maps were loaded) and the trajectories (truth, odometry,
// estimate: the ones that exist), with the events where the truth was and the loss marked;
// below the metrics the error over time (estimate, odometry and heading in their own panels),
// the filter's statistics over time (one figure per level, with filter_run), and the estimated
// map (map_png). Figures carry file names (map_over_truth.png, trajectories.png, errors.png,
// filter.png or filter_<level>.png) for report::WriteReportFiles.
report::ReportInputs MakeRunReport(const EvalResult& result, const RunReportOptions& options);

}  // namespace dpslam::cli
