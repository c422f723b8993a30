#pragma once
// `dpslam simulate`: load a scenario, run the simulator, write the output folder
// (DESIGN.md section 2). Shared with `dpslam run`.

#include <cstdint>
#include <filesystem>
#include <optional>

#include "dpsim/simulation_output.hpp"
#include "dpslam/memory_budget.hpp"

namespace dpslam::cli {

struct SimulateJob {
  std::filesystem::path scenario_path;
  std::filesystem::path out_dir;
  std::optional<std::uint64_t> seed;  // overrides the scenario's seed
  bool quiet = false;                 // no progress line
  std::uint64_t max_memory_bytes = dpslam::DefaultMemoryBudget();  // --max-memory
};

// Loads a scenario for the tools: its world within `max_memory_bytes`, and `expect:` names
// checked against the metrics that eval produces.
dpsim::Scenario LoadScenarioForTools(const std::filesystem::path& path,
                                     std::uint64_t max_memory_bytes);

// Prints a warning to stderr for every leg of the scenario's route that passes through its world
// (dpsim::RouteObstructions): the robot will push against the obstacle there, not go round it.
void WarnAboutRouteObstructions(const dpsim::Scenario& scenario,
                                const std::filesystem::path& path);

struct SimulateResult {
  dpsim::Scenario scenario;
  std::uint64_t seed = 0;
  dpsim::SimulationSummary summary;
};

// Runs the job, showing a progress line (simulated seconds) on a terminal unless quiet. Throws
// dpslam::InputError for a bad scenario or world.
SimulateResult RunSimulateJob(const SimulateJob& job);
// The same with the scenario of job.scenario_path already loaded (by LoadScenarioForTools).
SimulateResult RunSimulateJob(const SimulateJob& job, dpsim::Scenario scenario);

}  // namespace dpslam::cli
