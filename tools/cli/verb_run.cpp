// `dpslam run SCENARIO.yaml -o DIR`: simulate, map, eval, report (DESIGN.md section 2).
//
// Everything lands in DIR, side by side: the simulator's files (log.clf, truth.tum,
// odometry.tum, events.csv, world.pgm/.yaml, truth.relations, scenario.yaml), the filter's
// (map.pgm/.yaml/.png, trajectory.tum/.clf, run.json), metrics.json, track_health.json (the
// lost-track detector with the truth), report.html with its pictures and, with --animate,
// animation.png. The SLAM options are the scenario's `slam:` block (same sections and keys as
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
#include "cli/memory_option.hpp"
#include "cli/output_folder.hpp"
#include "cli/simulate_job.hpp"
#include "cli/slam_config.hpp"
#include "cli/verbs.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "report/run_stats.hpp"
#include "report/verdict.hpp"

namespace dpslam::cli {
namespace {

// One line on the filter for the report: size, and the rare-event options when they are on.
std::string FilterSummary(const SlamOptions& slam) {
  std::string line =
      slam.filter.mode == FilterMode::kFlat
          ? fmt::format("flat DP-SLAM, P = {}, S = {}", slam.filter.particles,
                        slam.filter.Samples())
          : fmt::format(
                "hierarchical DP-SLAM, {} levels: low P = {}, S = {}; high P = {}, "
                "S = {}; segments of {} scans",
                slam.hierarchy.levels, slam.filter.particles, slam.filter.Samples(),
                slam.hierarchy.particles, slam.hierarchy.Samples(), slam.hierarchy.segment_scans);
  if (slam.motion.outlier_share > 0.0) {
    line +=
        fmt::format("; motion outlier share {:g} ({:g} cells, {:g} rad)", slam.motion.outlier_share,
                    slam.motion.outlier_sigma_c_cells, slam.motion.outlier_sigma_t_rad);
  }
  if (slam.motion.scan_match_share > 0.0) {
    line += fmt::format("; scan-matched proposal share {:g}", slam.motion.scan_match_share);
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
    MemoryOption memory;
    bool quiet = false;
    bool animate = false;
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
  args->memory.AddTo(*command);
  command->add_flag("--animate", args->animate,
                    "also write DIR/animation.png (animated PNG: the map growing, the particles, "
                    "the estimate against the truth), shown in the report");
  return [args] {
    // The scenario (its world, expect: names and slam: block) and its filter options are
    // checked before anything is simulated.
    RequireComplete(args->scenario);
    const std::uint64_t budget = args->memory.Bytes();
    dpsim::Scenario scenario = LoadScenarioForTools(args->scenario, budget);
    WarnAboutRouteObstructions(scenario, args->scenario);
    const std::filesystem::path dir = args->output;
    MapJobOptions map;
    map.log_path = dir / "log.clf";
    map.output_dir = dir;
    map.max_memory_bytes = budget;
    map.slam = ScenarioSlamOptions(scenario);
    args->overrides.ApplyTo(map.slam);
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
    simulate.max_memory_bytes = budget;
    const SimulateResult simulated = RunSimulateJob(simulate, std::move(scenario));
    folder.Done(OutputStage::kSimulation);

    if (args->overrides.max_scans) map.max_scans = *args->overrides.max_scans;
    map.quiet = args->quiet;
    map.record_particles = args->animate;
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
    eval.max_memory_bytes = budget;
    // The run made its own inputs; with --max-scans they cover part of the truth: score what
    // can be scored (warnings), the expect: bounds judge (a missing metric fails its bound).
    eval.partial = true;
    EvalResult result = RunEval(eval);
    for (const std::string& warning : result.warnings) {
      fmt::print(stderr, "warning: {}\n", warning);
    }
    report::FilterRun filter_run = report::ReadRunJson(mapped.run_json);
    report::StampIterations(filter_run, result.estimate);
    const dpeval::TrackHealth health = AssessRun(result, filter_run);
    AddTrackMetrics(result.metrics, health);
    WriteFileAtomically(dir / "metrics.json", MetricsToJson(result.metrics));
    WriteFileAtomically(dir / "track_health.json", TrackHealthJson(health, filter_run.levels));

    RunReportOptions report;
    report.scenario_name = simulated.scenario.name;
    report.expect = simulated.scenario.expect;
    report.events = ReadEventsCsv(dir / "events.csv");
    report.map_png = ReadBytes(dir / "map.png");
    report.filter_run = filter_run;
    report.health = health;
    if (args->animate) {
      WriteRunAnimation(dir / "log.clf", result.estimate, result.truth, mapped.particle_history,
                        report.events, health.lost_at_s, dir / "animation.png");
      report.animation_file = "animation.png";
    }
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
    const report::Verdict verdict = report::MakeVerdict(checks, &health, filter_run.levels);
    if (health.lost) {
      fmt::print(stderr, "dpslam run {}: {}\n", simulated.scenario.name,
                 report::VerdictLine(verdict));
    }
    if (!args->quiet) {
      if (!health.lost) {
        fmt::print("dpslam run {}: {}\n", simulated.scenario.name, report::VerdictLine(verdict));
      }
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
