// `dpslam run SCENARIO.yaml -o DIR`: simulate, map, eval, report (DESIGN.md section 2).
//
// Everything lands in DIR, side by side: the simulator's files (log.clf, truth.tum,
// odometry.tum, events.csv, world.pgm/.yaml, truth.relations, scenario.yaml), the filter's
// (map.pgm/.yaml/.png, trajectory.tum/.clf, run.json), metrics.json and report.html with its
// pictures. The SLAM options are the scenario's `slam:` block (same sections and keys as
// `dpslam map --config`), then the command-line overrides. Exit 3 when an `expect:` bound fails.

#include <fmt/core.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include "cli/command_line.hpp"
#include "cli/eval_job.hpp"
#include "cli/eval_report.hpp"
#include "cli/exit_codes.hpp"
#include "cli/filter_overrides.hpp"
#include "cli/map_job.hpp"
#include "cli/output_folder.hpp"
#include "cli/simulate_job.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {
namespace {

// One line on the filter for the report: size, and the rare-event options when they are on.
std::string FilterSummary(const SlamOptions& slam) {
  std::string line =
      fmt::format("flat DP-SLAM, P = {}, S = {}", slam.filter.particles, slam.filter.Samples());
  if (slam.motion.outlier_share > 0.0) {
    line +=
        fmt::format("; motion outlier share {:g} ({:g} cells, {:g} rad)", slam.motion.outlier_share,
                    slam.motion.outlier_sigma_c_cells, slam.motion.outlier_sigma_t_rad);
  }
  if (slam.filter.recovery_drop > 0.0) {
    line += fmt::format("; recovery when the best log weight drops {:g} below the median",
                        slam.filter.recovery_drop);
  }
  return line;
}

std::vector<std::uint8_t> ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string FormatBound(const report::BoundCheck& check) {
  const std::string value = check.value ? fmt::format("{:.4g}", *check.value) : "missing";
  return fmt::format("{} = {} (bound {} {:.4g})", check.metric, value,
                     check.lower ? ">=" : "<=", check.bound);
}

}  // namespace

VerbMain AddRunVerb(CLI::App& app) {
  struct Args {
    std::string scenario;
    std::filesystem::path output;
    std::optional<std::uint64_t> sim_seed;
    FilterOverrides overrides;
    bool quiet = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = AddVerb(
      app, "run",
      "Simulate a scenario, map its log with DP-SLAM, score the result against ground truth and "
      "write DIR/report.html and DIR/metrics.json; exit 3 when an expect: bound fails",
      "dpslam run scenarios/loop_5laps.yaml -o out/loop_5laps --sim-seed 2 --filter-seed 3");
  command->add_option("scenario", args->scenario, "scenario file (scenarios/*.yaml)")
      ->required()
      ->type_name("SCENARIO.yaml");
  AddOutputFolder(*command, args->output, "output folder");
  AddSimSeed(*command, args->sim_seed);
  args->overrides.AddTo(*command, "the scenario's slam: block");
  AddQuiet(*command, args->quiet, "no progress lines and no summary");
  return [args] {
    // The scenario and its filter options are checked before anything is simulated.
    RequireComplete(args->scenario);
    dpsim::Scenario scenario = dpsim::LoadScenario(args->scenario);
    const std::filesystem::path dir = args->output;
    MapJobOptions map;
    map.log_path = dir / "log.clf";
    map.output_dir = dir;
    map.slam =
        ParseSlamConfigYaml(scenario.slam_config_yaml,
                            scenario.source.empty() ? args->scenario : scenario.source.string());
    args->overrides.ApplyTo(map.slam.filter);
    if (const std::string problem = args->overrides.UsageProblem(map.slam); !problem.empty()) {
      fmt::print(stderr, "dpslam run: {}\n", problem);
      return kExitBadUsage;
    }

    OutputFolder folder(dir, "run", OutputStage::kSimulation, OutputStage::kEvaluation);
    SimulateJob simulate;
    simulate.scenario_path = args->scenario;
    simulate.out_dir = dir;
    simulate.seed = args->sim_seed;
    simulate.quiet = args->quiet;
    const SimulateResult simulated = RunSimulateJob(simulate, std::move(scenario));
    folder.Done(OutputStage::kSimulation);

    if (args->overrides.max_scans) map.max_scans = *args->overrides.max_scans;
    map.quiet = args->quiet;
    const MapJobResult mapped = RunMapJob(map);
    folder.Done(OutputStage::kMap);

    EvalJobOptions eval;
    eval.estimate_path = mapped.trajectory_tum;
    eval.truth_path = dir / "truth.tum";
    eval.relations_path = dir / "truth.relations";
    eval.odometry_path = dir / "odometry.tum";
    eval.map_path = mapped.map_yaml;
    eval.truth_map_path = dir / "world.yaml";
    eval.log_path = dir / "log.clf";  // map recall counts the walls the laser truly saw
    const EvalResult result = RunEval(eval);
    for (const std::string& warning : result.warnings) {
      fmt::print(stderr, "warning: {}\n", warning);
    }
    WriteFileAtomically(dir / "metrics.json", MetricsToJson(result.metrics));

    RunReportOptions report;
    report.scenario_name = simulated.scenario.name;
    report.expect = simulated.scenario.expect;
    report.events = ReadEventsCsv(dir / "events.csv");
    report.map_png = ReadBytes(dir / "map.png");
    report.facts = {
        {"scenario", args->scenario},
        {"sim seed", std::to_string(simulated.seed)},
        {"filter seed", std::to_string(map.slam.filter.seed)},
        {"simulated", fmt::format("{:.1f} s, {:.1f} m, {} scans, {} rare events",
                                  simulated.summary.simulated_s, simulated.summary.distance_m,
                                  simulated.summary.scans, simulated.summary.events)},
        {"filter", FilterSummary(map.slam)},
        {"mapping", fmt::format("{} scans ({} processed), {:.1f} ms per processed scan "
                                "(p95 {:.1f}), {:.1f} s wall, {:.1f} s CPU",
                                mapped.scans, mapped.iterations, mapped.ms_per_scan_mean,
                                mapped.ms_per_scan_p95, mapped.wall_s, mapped.cpu_s)},
    };
    const report::ReportInputs inputs = MakeRunReport(result, report);
    report::WriteReportFiles(dir, inputs);
    folder.Done(OutputStage::kEvaluation);

    const std::vector<report::BoundCheck> checks =
        report::CheckBounds(result.metrics, simulated.scenario.expect);
    const bool pass = report::AllPass(checks);
    if (!args->quiet) {
      fmt::print("dpslam run {}: {}\n", simulated.scenario.name,
                 pass ? "all bounds met" : "BOUNDS FAILED");
      fmt::print("  map:     {}\n", (dir / "map.png").string());
      fmt::print("  metrics: {}\n", (dir / "metrics.json").string());
      fmt::print("  report:  {}\n", (dir / "report.html").string());
    }
    for (const report::BoundCheck& check : checks) {
      if (!check.pass) fmt::print(stderr, "expect failed: {}\n", FormatBound(check));
    }
    return pass ? kExitOk : kExitExpectationsFailed;
  };
}

}  // namespace dpslam::cli
