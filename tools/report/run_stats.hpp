#pragma once
// The filter's statistics as run.json carries them, for the report and the lost-track
// detector (dpeval/track_health.hpp): reading both layouts of run.json, building the levels
// from the library's statistics, and the detector's result as JSON.
//
// run.json layouts read:
// - levels: `"mode": "flat" | "hierarchical"` and `"levels": [{"level": 0, "name": "low",
//   "particles": P, "samples": S, "iterations": [...]}, ...]`, where a high-level iteration
//   also has "first_scan" and "last_scan";
// - flat (before levels): a top-level `"iterations": [...]`, P and S from
//   config.filter.particles and config.filter.samples_resolved.
// Each iteration has the fields of dpslam::IterationStats as `dpslam map` writes them
// (iteration, scan, proposals, recovery_proposals, after_cheap, after_full, kept_distinct,
// ancestry_nodes, grid_entries, cache_rows, best_log_weight, ms).
// Optional `"motion"` (null, or absent before issue 11): `{"source": "...", "learn": bool,
// "start": {numbers}, "final": {numbers}, "updates": [{"step": n, "pairs": n, "model":
// {numbers}}, ...]}`, the numbers being the motion model's mean_*, sigma_* and min_sigma_*.

#include <cstddef>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dpeval/track_health.hpp"
#include "dpslam/filter/filter_engine.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace dpslam::report {

// The motion model of a run (run.json's `motion`): where it started and, when it learns, every
// update. Numbers by their option names (mean_d_d, sigma_t_t, min_sigma_t_rad, ...).
struct MotionModelRun {
  using Numbers = std::map<std::string, double>;
  struct Update {
    std::size_t step = 0;   // processed scans before the update
    std::size_t pairs = 0;  // steps of the best lineage it fitted
    Numbers model;
    bool refit = false;  // a refit to a whole pass's path ("kind": "refit"), not the online learner
  };
  std::string source;  // "unbiased", "given", "duke (DP-SLAM native log)", ...
  bool learn = false;
  std::size_t passes = 1;  // passes over the log (MotionLearnOptions::passes; absent before it)
  Numbers start;
  Numbers final;
  std::vector<Update> updates;
};

struct FilterRun {
  std::string mode = "flat";
  std::vector<dpeval::FilterLevel> levels;  // in level order; time_s still unset (0)
  std::optional<MotionModelRun> motion;     // absent in run.json files before issue 11
  // The laser sigma the scan level used and why (run.json's laser_sigma; absent before it).
  std::optional<double> laser_sigma_m;
  std::string laser_sigma_source;
};

// One line for a person: the model's source, and when it learned, how many updates (and refits
// between passes) moved the travel and turn means (mean_d_d, mean_t_t) and the turn deviation
// from where to where.
std::string MotionModelSummary(const MotionModelRun& motion);

// Parses run.json text; `source` names the file in errors. Throws InputError naming the file
// and the field (e.g. "levels[1].iterations[3].best_log_weight") when a field is missing or
// has the wrong type.
FilterRun ParseRunJson(const std::string& text, const std::string& source);
// Reads and parses `path`. Throws InputError when it cannot be read or parsed.
FilterRun ReadRunJson(const std::filesystem::path& path);

// Sets every iteration's time_s to the timestamp of its scan in `trajectory` (one pose per
// scan, as trajectory.tum has); iterations whose scan lies past its end keep their scan index.
void StampIterations(FilterRun& run, const Trajectory& trajectory);

// One level from the library's statistics; `scan_times_s[i]` is the timestamp of scan i.
dpeval::FilterLevel LevelFromStatistics(const std::vector<IterationStats>& statistics,
                                        const std::vector<double>& scan_times_s,
                                        std::size_t particles, std::size_t samples,
                                        std::string name = "flat");

// The detector's result for run.json / metrics.json: lost, lost_at_s, truth_used, the error
// jump and every episode with what the filter saw (levels named from `levels`).
nlohmann::ordered_json TrackHealthToJson(const dpeval::TrackHealth& health,
                                         const std::vector<dpeval::FilterLevel>& levels);

}  // namespace dpslam::report
