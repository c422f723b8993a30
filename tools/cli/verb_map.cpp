// `dpslam map LOG -o DIR`: flat DP-SLAM over a log (DESIGN.md section 2).

#include <fmt/core.h>

#include <optional>
#include <string>

#include "cli/exit_codes.hpp"
#include "cli/filter_overrides.hpp"
#include "cli/map_job.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/error.hpp"

namespace dpslam::cli {

VerbMain AddMapVerb(CLI::App& app) {
  struct Args {
    std::string log;
    std::string output;
    std::string config;
    FilterOverrides overrides;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "map",
      "Run DP-SLAM over a log (CARMEN .clf/.log, gzipped or not, or DP-SLAM native) and write "
      "DIR/map.pgm, map.yaml, map.png, trajectory.tum, trajectory.clf and run.json. The filter is "
      "filter.mode of the config (flat or hierarchical); --flat forces the flat filter.");
  command->add_option("log", args->log, "input log")->required();
  command->add_option("-o,--output", args->output, "output directory")->required();
  command->add_option("--config", args->config,
                      "SLAM options YAML (sections laser, motion, filter, hierarchy; unknown keys rejected)");
  args->overrides.AddTo(*command, "--seed");
  command->add_flag("-q,--quiet", args->quiet, "no progress line");
  return [args] {
    MapJobOptions job;
    job.log_path = args->log;
    job.output_dir = args->output;
    if (!args->config.empty()) job.slam = LoadSlamConfig(args->config);
    args->overrides.ApplyTo(job.slam);
    if (args->overrides.max_scans) job.max_scans = *args->overrides.max_scans;
    job.quiet = args->quiet;
    const MapJobResult result = RunMapJob(job);
    if (!args->quiet) {
      fmt::print("dpslam map: {} scans ({} processed), {:.1f} ms per processed scan (p95 {:.1f}), "
                 "{:.1f} s wall; wrote {}\n",
                 result.scans, result.iterations, result.ms_per_scan_mean, result.ms_per_scan_p95,
                 result.wall_s, job.output_dir.string());
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
