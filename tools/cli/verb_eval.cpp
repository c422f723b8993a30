// `dpslam eval`: scores a trajectory (and a map) against ground truth or relations
// (DESIGN.md sections 2 and 6), prints a table and writes the metrics as JSON.

#include <fmt/core.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/command_line.hpp"
#include "cli/eval_job.hpp"
#include "cli/eval_report.hpp"
#include "cli/exit_codes.hpp"
#include "cli/output_folder.hpp"
#include "cli/verbs.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {

VerbMain AddEvalVerb(CLI::App& app) {
  CLI::App* command = AddVerb(
      app, "eval",
      "Score a trajectory against ground truth (--truth) or relations (--relations), and a map "
      "against a truth map (--map --truth-map) or its own scans (--map --log: crispness); "
      "prints a table, or the metrics as JSON",
      "dpslam eval --estimate out/x/trajectory.tum --truth out/x/truth.tum -o out/x/metrics.json");
  auto options = std::make_shared<EvalJobOptions>();
  auto output_path = std::make_shared<std::filesystem::path>();
  auto json = std::make_shared<bool>(false);
  auto quiet = std::make_shared<bool>(false);
  auto report_dir = std::make_shared<std::string>();
  auto events_path = std::make_shared<std::string>();
  const auto file = [](CLI::Option* option) { return option->type_name("FILE"); };
  file(command->add_option("--estimate", options->estimate_path, "estimated trajectory (TUM)"))
      ->required();
  file(command->add_option("--truth", options->truth_path,
                           WithDefault("true trajectory (TUM)", "none")));
  file(command->add_option(
      "--relations", options->relations_path,
      WithDefault("relations file (Kümmerle et al. 2009: t1 t2 x y z roll pitch yaw)", "none")));
  file(command->add_option(
      "--odometry", options->odometry_path,
      WithDefault("raw odometry trajectory (TUM), for the odometry ATE and drift", "none")));
  file(command->add_option("--map", options->map_path,
                           WithDefault("estimated map (map_server YAML)", "none")));
  file(command->add_option("--truth-map", options->truth_map_path,
                           WithDefault("ground-truth raster (map_server YAML)", "none")));
  file(command->add_option(
      "--log", options->log_path,
      WithDefault("the log the map was built from: the crispness of --map, and with --truth and "
                  "--truth-map the walls the laser saw (map recall)",
                  "none")));
  AddOutputFile(*command, *output_path, "write the metrics to this JSON file", "none");
  command->add_flag("--json", *json, "print the metrics as JSON instead of the table");
  AddNumber(*command, "--loop-radius", options->loop_closure.revisit_radius_m,
            "loop closure: revisit radius in metres", "M", NumberAbove(0.0, false));
  AddNumber(*command, "--loop-min-travel", options->loop_closure.min_travel_m,
            "loop closure: metres of travel between the two visits", "M", NumberAbove(0.0, true));
  command
      ->add_option(
          "--report", *report_dir,
          WithDefault("also write DIR/report.html and its pictures (DIR created if needed)",
                      "no report"))
      ->type_name("DIR");
  file(command->add_option(
      "--events", *events_path,
      WithDefault("the simulator's events.csv, marked on the error plot of --report", "none")));
  AddQuiet(*command, *quiet, "print no table");
  command->add_flag("--partial", options->partial,
                    "score what can be scored instead of refusing inputs that cannot be scored "
                    "(fewer than two poses, no time overlap): warnings instead of exit 1");
  command->add_flag("--ignore-timestamps", options->log_read.ignore_timestamps,
                    "read --log in file order regardless of its time stamps (as map did)");
  return [options, output_path, json, quiet, report_dir, events_path]() {
    if (!events_path->empty() && report_dir->empty()) {
      fmt::print(stderr, "dpslam eval: --events needs --report\n");
      return kExitBadUsage;
    }
    if (const std::string problem = CheckEvalOptions(*options); !problem.empty()) {
      fmt::print(stderr, "dpslam eval: {}\n", problem);
      return kExitBadUsage;
    }
    for (const std::filesystem::path* input :
         {&options->estimate_path, &options->truth_path, &options->relations_path,
          &options->odometry_path, &options->map_path, &options->truth_map_path,
          &options->log_path}) {
      if (!input->empty()) RequireComplete(*input);
    }
    if (!events_path->empty()) RequireComplete(*events_path);
    const EvalResult result = RunEval(*options);
    for (const std::string& warning : result.warnings) {
      fmt::print(stderr, "warning: {}\n", warning);
    }
    if (*json) {
      fmt::print("{}", MetricsToJson(result.metrics));
    } else if (!*quiet) {
      fmt::print("{}", FormatMetricsTable(result));
    }
    if (!output_path->empty()) WriteFileAtomically(*output_path, MetricsToJson(result.metrics));
    if (!report_dir->empty()) {
      RunReportOptions report;
      report.facts.emplace_back("estimate", options->estimate_path.string());
      for (const auto& [name, path] :
           {std::pair<const char*, const std::filesystem::path*>{"truth", &options->truth_path},
            {"relations", &options->relations_path},
            {"odometry", &options->odometry_path},
            {"map", &options->map_path},
            {"truth map", &options->truth_map_path},
            {"log", &options->log_path}}) {
        if (!path->empty()) report.facts.emplace_back(name, path->string());
      }
      if (!events_path->empty()) report.events = ReadEventsCsv(*events_path);
      report::ReportInputs inputs = MakeRunReport(result, report);
      inputs.title = "dpslam eval report";
      OutputFolder folder(*report_dir, "eval", OutputStage::kEvaluation, OutputStage::kEvaluation);
      report::WriteReportFiles(*report_dir, inputs);
      folder.Done(OutputStage::kEvaluation);
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
