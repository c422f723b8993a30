#pragma once
// The work of `dpslam map` (DESIGN.md section 2), callable from `dpslam run`: reads a log,
// runs the filter of slam.filter.mode (hierarchical or flat) over it and writes, atomically,
// into the output directory:
// map.pgm + map.yaml, map.png (map with the trajectory), trajectory.tum (one pose per scan),
// trajectory.clf (FLASER lines with both pose triples set to the estimate) and run.json (with
// "track_health", the lost-track detector on the filter's statistics).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dpeval/track_health.hpp"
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

// Runs the job. Throws dpslam::InputError for an unreadable log, bad options, or a map that
// would outgrow the memory budget (naming the log line of the scan). A log whose scans observe
// nothing (0 beams) gives a 1 x 1 map of unknown.
MapJobResult RunMapJob(const MapJobOptions& options);

}  // namespace dpslam::cli
