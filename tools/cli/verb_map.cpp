// `dpslam map LOG -o DIR`: flat DP-SLAM over a log (DESIGN.md section 2).

#include <fmt/core.h>

#include <optional>
#include <string>

#include "cli/eval_report.hpp"
#include "cli/exit_codes.hpp"
#include "cli/filter_overrides.hpp"
#include "cli/map_job.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "report/verdict.hpp"

namespace dpslam::cli {

VerbMain AddMapVerb(CLI::App& app) {
  struct Args {
    std::string log;
    std::string output;
    std::string config;
    FilterOverrides overrides;
    bool flat = false;
    bool quiet = false;
    bool animate = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "map",
      "Run DP-SLAM over a log (CARMEN .clf/.log, gzipped or not, or DP-SLAM native) and write "
      "DIR/map.pgm, map.yaml, map.png, trajectory.tum, trajectory.clf and run.json. Only the "
      "flat filter is built so far: --flat is accepted and is the only mode.");
  command->add_option("log", args->log, "input log")->required();
  command->add_option("-o,--output", args->output, "output directory")->required();
  command->add_option("--config", args->config,
                      "SLAM options YAML (sections laser, motion, filter; unknown keys rejected)");
  args->overrides.AddTo(*command, "--seed");
  command->add_flag("--flat", args->flat, "flat DP-SLAM (the only mode built so far)");
  command->add_flag("-q,--quiet", args->quiet, "no progress line");
  command->add_flag("--animate", args->animate,
                    "also write DIR/animation.png (animated PNG: the map growing, the particles, "
                    "the estimate)");
  return [args] {
    MapJobOptions job;
    job.log_path = args->log;
    job.output_dir = args->output;
    if (!args->config.empty()) job.slam = LoadSlamConfig(args->config);
    args->overrides.ApplyTo(job.slam.filter);
    if (args->overrides.max_scans) job.max_scans = *args->overrides.max_scans;
    job.quiet = args->quiet;
    job.record_particles = args->animate;
    const MapJobResult result = RunMapJob(job);
    if (args->animate) {
      WriteRunAnimation(job.log_path, ReadTum(result.trajectory_tum), {}, result.particle_history,
                        {}, result.health.lost_at_s, job.output_dir / "animation.png");
    }
    const std::string track = report::TrackHealthLine(result.health, result.levels);
    if (result.health.lost) fmt::print(stderr, "dpslam map: {}\n", track);
    if (!args->quiet) {
      if (!result.health.lost) fmt::print("dpslam map: {}\n", track);
      fmt::print("dpslam map: {} scans ({} processed), {:.1f} ms per processed scan (p95 {:.1f}), "
                 "{:.1f} s wall; wrote {}\n",
                 result.scans, result.iterations, result.ms_per_scan_mean, result.ms_per_scan_p95,
                 result.wall_s, job.output_dir.string());
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
