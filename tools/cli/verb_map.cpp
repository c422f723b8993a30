// `dpslam map LOG -o DIR`: flat DP-SLAM over a log (DESIGN.md section 2).

#include <fmt/core.h>

#include <filesystem>
#include <optional>
#include <string>

#include "cli/command_line.hpp"
#include "cli/exit_codes.hpp"
#include "cli/filter_overrides.hpp"
#include "cli/map_job.hpp"
#include "cli/output_folder.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/log_io.hpp"

namespace dpslam::cli {

VerbMain AddMapVerb(CLI::App& app) {
  struct Args {
    std::string log;
    std::filesystem::path output;
    std::string config;
    FilterOverrides overrides;
    bool flat = false;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = AddVerb(
      app, "map",
      "Run DP-SLAM over a log (CARMEN .clf/.log, gzipped or not, or DP-SLAM native) and write "
      "DIR/map.pgm, map.yaml, map.png, trajectory.tum, trajectory.clf and run.json. Only the "
      "flat filter is built so far: --flat is accepted and is the only mode.",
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
  command->add_flag("--flat", args->flat, "flat DP-SLAM (the only mode built so far)");
  AddQuiet(*command, args->quiet, "no progress line and no summary");
  return [args] {
    RequireComplete(args->log);
    MapJobOptions job;
    job.log_path = args->log;
    job.output_dir = args->output;
    if (!args->config.empty()) {
      RequireComplete(args->config);
      job.slam = LoadSlamConfig(args->config);
    }
    args->overrides.ApplyTo(job.slam.filter);
    if (const std::string problem = args->overrides.UsageProblem(job.slam); !problem.empty()) {
      fmt::print(stderr, "dpslam map: {}\n", problem);
      return kExitBadUsage;
    }
    if (args->overrides.max_scans) job.max_scans = *args->overrides.max_scans;
    job.quiet = args->quiet;
    DetectLogFormat(job.log_path);  // a log that cannot be read fails before the folder changes
    OutputFolder folder(job.output_dir, "map", OutputStage::kMap, OutputStage::kMap);
    const MapJobResult result = RunMapJob(job);
    folder.Done(OutputStage::kMap);
    if (!args->quiet) {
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
