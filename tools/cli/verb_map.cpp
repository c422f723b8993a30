// `dpslam map LOG -o DIR`: flat DP-SLAM over a log (DESIGN.md section 2).

#include <fmt/core.h>

#include <filesystem>
#include <optional>
#include <string>

#include "cli/command_line.hpp"
#include "cli/eval_report.hpp"
#include "cli/exit_codes.hpp"
#include "cli/filter_overrides.hpp"
#include "cli/map_job.hpp"
#include "cli/memory_option.hpp"
#include "cli/output_folder.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "report/verdict.hpp"

namespace dpslam::cli {

VerbMain AddMapVerb(CLI::App& app) {
  struct Args {
    std::string log;
    std::filesystem::path output;
    std::string config;
    FilterOverrides overrides;
    MemoryOption memory;
    bool quiet = false;
    bool ignore_timestamps = false;
    bool animate = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = AddVerb(
      app, "map",
      "Run DP-SLAM over a log (CARMEN .clf/.log, gzipped or not, or DP-SLAM native) and write "
      "DIR/map.pgm, map.yaml, map.png, trajectory.tum, trajectory.clf and run.json. The filter is "
      "the config's filter.mode (flat or hierarchical); --flat forces the flat filter.",
      "dpslam map ../shared/data/dpslam/loop5.log -o out/loop5 --particles 30");
  command->add_option("log", args->log, "input log")->required()->type_name("LOG");
  AddOutputFolder(*command, args->output, "output folder");
  command
      ->add_option("--config", args->config,
                   WithDefault("SLAM options YAML (sections laser, motion, filter; unknown keys "
                               "rejected)",
                               "none: the defaults of slam_options.hpp"))
      ->type_name("SLAM.yaml");
  args->overrides.AddTo(*command, "the config");
  AddQuiet(*command, args->quiet, "no progress line and no summary");
  args->memory.AddTo(*command);
  command->add_flag("--ignore-timestamps", args->ignore_timestamps,
                    "read the log in file order regardless of its time stamps (zero, garbage or "
                    "going backwards); scans are then stamped with their index");
  command->add_flag("--animate", args->animate,
                    "also write DIR/animation.png (animated PNG: the map growing, the particles, "
                    "the estimate)");
  return [args] {
    RequireComplete(args->log);
    MapJobOptions job;
    job.log_path = args->log;
    job.output_dir = args->output;
    if (!args->config.empty()) {
      RequireComplete(args->config);
      job.slam = LoadSlamConfig(args->config);
    }
    args->overrides.ApplyTo(job.slam);
    if (const std::string problem = args->overrides.UsageProblem(job.slam); !problem.empty()) {
      fmt::print(stderr, "dpslam map: {}\n", problem);
      return kExitBadUsage;
    }
    if (args->overrides.max_scans) job.max_scans = *args->overrides.max_scans;
    job.quiet = args->quiet;
    job.max_memory_bytes = args->memory.Bytes();
    job.log_read.ignore_timestamps = args->ignore_timestamps;
    job.record_particles = args->animate;
    DetectLogFormat(job.log_path);  // a log that cannot be read fails before the folder changes
    OutputFolder folder(job.output_dir, "map", OutputStage::kMap, OutputStage::kMap);
    const MapJobResult result = RunMapJob(job);
    if (args->animate) {
      WriteRunAnimation(job.log_path, ReadTum(result.trajectory_tum), {}, result.particle_history,
                        {}, result.health.lost_at_s, job.output_dir / "animation.png");
    }
    folder.Done(OutputStage::kMap);
    const std::string track = report::TrackHealthLine(result.health, result.levels);
    if (result.health.lost) fmt::print(stderr, "dpslam map: {}\n", track);
    if (!args->quiet) {
      if (!result.health.lost) fmt::print("dpslam map: {}\n", track);
      fmt::print(
          "dpslam map: {} scans ({} processed), {:.1f} ms per processed scan (p95 {:.1f}), "
          "{:.1f} s wall; wrote {}\n",
          result.scans, result.iterations, result.ms_per_scan_mean, result.ms_per_scan_p95,
          result.wall_s, job.output_dir.string());
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
