#pragma once
// The work of `dpslam map` (DESIGN.md section 2), callable from `dpslam run`: reads a log,
// runs the filter of slam.filter.mode (hierarchical or flat) over it and writes, atomically,
// into the output directory (the last pass's, MapLog):
// map.pgm + map.yaml, map.png (map with the trajectory), trajectory.tum (one pose per scan),
// trajectory.clf (FLASER lines with both pose triples set to the estimate) and run.json (with
// "track_health", the lost-track detector on the filter's statistics).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dpeval/track_health.hpp"
#include "dpslam/filter/motion_learner.hpp"
#include "dpslam/filter/slam_filter.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/memory_budget.hpp"
#include "report/animation.hpp"

namespace dpslam::cli {

struct MapJobOptions {
  std::filesystem::path log_path;
  std::filesystem::path output_dir;
  LogReadOptions log_read;  // ignore_timestamps
  // The memory budget (--max-memory): the filter's grid and cache (SlamOptions'
  // filter.max_memory_bytes is set from it) and the scans kept for the outputs.
  std::uint64_t max_memory_bytes = DefaultMemoryBudget();
  SlamOptions slam;
  std::size_t max_scans = 0;  // 0 = all scans
  bool quiet = false;         // no progress line
  bool record_particles = false;  // keep every iteration's particle poses (for --animate)
};


struct MapJobResult {
  std::size_t scans = 0;            // scans read and fed
  std::size_t iterations = 0;       // scans processed (past the gate)
  std::size_t no_return_readings = 0;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  double ms_per_scan_mean = 0.0;    // over processed scans
  double ms_per_scan_p95 = 0.0;
  std::filesystem::path map_yaml;
  std::filesystem::path trajectory_tum;
  std::filesystem::path run_json;
  std::vector<dpeval::FilterLevel> levels;  // the filter's statistics, stamped with scan times
  dpeval::TrackHealth health;               // from the statistics alone (also in run.json)
  std::vector<report::ParticleFrame> particle_history;  // with record_particles
};

// One refit between passes (MotionLearnOptions::passes): the model fitted to the whole path of
// the pass before, after `steps` processed scans of it.
struct MotionRefit {
  std::size_t steps = 0;
  std::size_t pairs = 0;
  MotionModelOptions model;
};

// A log mapped by `slam`'s filter over MotionLearnOptions::passes passes: while the run learns,
// each pass after the first maps the log again with the model refitted (FitMotionModel, the
// learner's inflation) to the whole path of the pass before against the odometry, given and not
// learned. The refit keeps two of the learner's limits (LimitedLikeTheLearner): a term the log
// hardly excited keeps the value the pass ended with, and each mean stays within
// max_mean_change of the start's; its deviations are the fit's (FitMotionModel's own minimum
// floors), not floored or capped. Stops early when a path has fewer than 3 gated steps with
// odometry.
struct MappedLog {
  std::unique_ptr<SlamFilter> filter;  // the last pass's
  std::vector<LaserScan> scans;        // kept for the outputs (within options' budget)
  std::optional<MotionLearner> first_pass_learner;  // the first pass's learner, if it had one
  std::vector<MotionRefit> refits;                  // one per pass after the first
};
// `result` gets the last pass's scan counts (and particle history); throws as RunMapJob.
MappedLog MapLog(const MapJobOptions& options, const SlamOptions& slam, MapJobResult& result);

// The odometry and the pose of `path` (one per scan) of every scan that has odometry.
struct PosesWithOdometry {
  std::vector<Pose2> odometry, path;
  std::size_t without_odometry = 0;
};
PosesWithOdometry WithOdometry(const std::vector<LaserScan>& scans,
                               const std::vector<Pose2>& path);

// Runs the job. Throws dpslam::InputError for an unreadable log, bad options, or a map that
// would outgrow the memory budget (naming the log line of the scan). A log whose scans observe
// nothing (0 beams) gives a 1 x 1 map of unknown.
MapJobResult RunMapJob(const MapJobOptions& options);

}  // namespace dpslam::cli
