// `dpslam simulate SCENARIO.yaml -o DIR [--sim-seed N] [-q]` (DESIGN.md section 2).

#include <fmt/core.h>

#include <memory>
#include <utility>

#include "cli/command_line.hpp"
#include "cli/exit_codes.hpp"
#include "cli/memory_option.hpp"
#include "cli/output_folder.hpp"
#include "cli/simulate_job.hpp"
#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddSimulateVerb(CLI::App& app) {
  CLI::App* command =
      AddVerb(app, "simulate",
              "Run a scenario in the Box2D simulator and write log.clf, truth.tum, odometry.tum, "
              "events.csv, world.pgm + world.yaml, truth.relations and scenario.yaml",
              "dpslam simulate scenarios/tiny_room.yaml -o out/tiny_room --sim-seed 7");
  auto job = std::make_shared<SimulateJob>();
  command->add_option("scenario", job->scenario_path, "scenario file (scenarios/*.yaml)")
      ->required()
      ->type_name("SCENARIO.yaml");
  AddOutputFolder(*command, job->out_dir, "output folder");
  AddSimSeed(*command, job->seed);
  AddQuiet(*command, job->quiet, "no progress line and no summary");
  auto memory = std::make_shared<MemoryOption>();
  memory->AddTo(*command);
  return [job, memory] {
    RequireComplete(job->scenario_path);
    job->max_memory_bytes = memory->Bytes();
    dpsim::Scenario scenario = LoadScenarioForTools(job->scenario_path, job->max_memory_bytes);
    WarnAboutRouteObstructions(scenario, job->scenario_path);
    OutputFolder folder(job->out_dir, "simulate", OutputStage::kSimulation,
                        OutputStage::kSimulation);
    const SimulateResult result = RunSimulateJob(*job, std::move(scenario));
    folder.Done(OutputStage::kSimulation);
    if (!result.summary.route_completed) {
      fmt::print(stderr, "warning: {}: the robot did not finish its route in {:.0f} s (stuck?)\n",
                 job->scenario_path.string(), result.summary.simulated_s);
    }
    if (!job->quiet) {
      fmt::print(
          "simulated {}: {:.1f} s, {:.1f} m, {} scans, {} odometry readings, {} events, "
          "seed {} -> {}\n",
          result.scenario.name, result.summary.simulated_s, result.summary.distance_m,
          result.summary.scans, result.summary.odometry_readings, result.summary.events,
          result.seed, job->out_dir.string());
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
