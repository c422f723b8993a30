#pragma once
// The report half of `dpslam run` (DESIGN.md section 2): turns an EvalResult, the simulator's
// rare events and the scenario's bounds into the pictures and the report.html inputs.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cli/eval_job.hpp"
#include "report/html_report.hpp"
#include "report/plots.hpp"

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
  std::vector<report::EventMark> events;                    // marked on the error plot
  std::vector<std::uint8_t> map_png;  // map.png of `dpslam map` (estimated map); empty: none
};

// The report inputs for `result`: the estimated map (map_png, when given), the map over the
// ground truth (when both maps were loaded), the trajectories (truth, estimate, odometry; the
// ones that exist) and the error over time with the events (when there is a truth); each
// figure lists its metrics beside it, and the whole metrics table comes with the bounds.
// Figures carry file names (map_over_truth.png, trajectories.png, errors.png) for
// report::WriteReportFiles.
report::ReportInputs MakeRunReport(const EvalResult& result, const RunReportOptions& options);

}  // namespace dpslam::cli
