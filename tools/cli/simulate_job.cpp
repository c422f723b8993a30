#include "cli/simulate_job.hpp"

#include <fmt/core.h>

#include <cmath>
#include <string>
#include <utility>

#include "cli/eval_job.hpp"
#include "cli/progress.hpp"

namespace dpslam::cli {

dpsim::Scenario LoadScenarioForTools(const std::filesystem::path& path,
                                     std::uint64_t max_memory_bytes) {
  dpsim::ScenarioLoadOptions options;
  options.known_metrics = MetricNames();
  options.max_memory_bytes = max_memory_bytes;
  return dpsim::LoadScenario(path, options);
}

void WarnAboutRouteObstructions(const dpsim::Scenario& scenario,
                                const std::filesystem::path& path) {
  for (const std::string& obstruction : dpsim::RouteObstructions(scenario)) {
    fmt::print(stderr, "warning: {}: {}\n", path.string(), obstruction);
  }
}

SimulateResult RunSimulateJob(const SimulateJob& job) {
  return RunSimulateJob(job, LoadScenarioForTools(job.scenario_path, job.max_memory_bytes));
}

SimulateResult RunSimulateJob(const SimulateJob& job, dpsim::Scenario scenario) {
  SimulateResult result;
  result.scenario = std::move(scenario);
  result.seed = job.seed.value_or(result.scenario.seed);
  const double expected_s = dpsim::ExpectedDuration(result.scenario);
  ProgressLine progress("simulate", "simulated s", static_cast<std::size_t>(std::ceil(expected_s)),
                        job.quiet);
  result.summary = dpsim::WriteSimulation(
      result.scenario, result.seed, job.out_dir,
      [&](double done_s, double) { progress.Update(static_cast<std::size_t>(done_s)); });
  progress.Finish();
  return result;
}

}  // namespace dpslam::cli
