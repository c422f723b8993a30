// `dpslam simulate SCENARIO.yaml -o DIR [--seed N] [--quiet]` (DESIGN.md section 2).

#include <fmt/core.h>

#include <memory>

#include "cli/exit_codes.hpp"
#include "cli/memory_option.hpp"
#include "cli/simulate_job.hpp"
#include "cli/verbs.hpp"

namespace dpslam::cli {

VerbMain AddSimulateVerb(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Run a scenario in the Box2D simulator and write log.clf, truth.tum, odometry.tum, "
      "events.csv, world.pgm + world.yaml, truth.relations and scenario.yaml");
  auto job = std::make_shared<SimulateJob>();
  auto seed = std::make_shared<std::uint64_t>(0);
  command->add_option("scenario", job->scenario_path, "Scenario file (scenarios/*.yaml)")->required();
  command->add_option("-o,--out", job->out_dir, "Output folder (created if needed)")->required();
  CLI::Option* seed_option =
      command->add_option("--seed", *seed, "Random seed (default: the scenario's seed)");
  command->add_flag("-q,--quiet", job->quiet, "No progress line and no summary");
  auto memory = std::make_shared<MemoryOption>();
  memory->AddTo(*command);
  return [job, seed, seed_option, memory] {
    if (seed_option->count() > 0) job->seed = *seed;
    job->max_memory_bytes = memory->Bytes();
    const SimulateResult result = RunSimulateJob(*job);
    if (!result.summary.route_completed) {
      fmt::print(stderr, "warning: {}: the robot did not finish its route in {:.0f} s (stuck?)\n",
                 job->scenario_path.string(), result.summary.simulated_s);
    }
    if (!job->quiet) {
      fmt::print("simulated {}: {:.1f} s, {:.1f} m, {} scans, {} odometry readings, {} events, "
                 "seed {} -> {}\n",
                 result.scenario.name, result.summary.simulated_s, result.summary.distance_m,
                 result.summary.scans, result.summary.odometry_readings, result.summary.events,
                 result.seed, job->out_dir.string());
    }
    return kExitOk;
  };
}

}  // namespace dpslam::cli
