// libFuzzer harness: the scenario loader and the route check, with the repository's worlds at
// ../worlds (as the shipped scenarios name them), its expect: names checked against eval's
// metric names.
#include <string>
#include <vector>

#include "dpsim/scenario.hpp"
#include "dpslam/error.hpp"
#include "fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The input sits in scratch/scenarios/, the worlds in scratch/worlds/.
  dpslam::fuzz::LinkInScratch(DPSLAM_SOURCE_DIR "/worlds", "worlds");
  std::filesystem::create_directories(dpslam::fuzz::ScratchDir() / "scenarios");
  dpsim::ScenarioLoadOptions options;
  options.known_metrics = {"ate_rmse_m", "map_f1", "map_ghost_share", "ate_ratio_to_odometry"};
  options.max_memory_bytes = dpslam::fuzz::kFuzzMemoryBudget;
  try {
    const auto path = dpslam::fuzz::WriteInput(data, size, "scenarios/scenario.yaml");
    const dpsim::Scenario scenario = dpsim::LoadScenario(path, options);
    dpsim::ScenarioToYaml(scenario, scenario.seed);
    dpsim::RouteObstructions(scenario);  // what `dpslam simulate` warns about
  } catch (const dpslam::InputError&) {
  }
  return 0;
}
