// Simulation speed as a multiple of real time (issue 3; numbers go to BENCHMARKS.md).
//   build/release/bin/dpslam_sim_bench --benchmark_filter=OfficeTour
// reports `realtime_x`: simulated seconds per wall-clock second on one core, laser and
// odometry included (the records go to an empty sink, no file output).

#include <benchmark/benchmark.h>

#include "dpsim/scenario.hpp"
#include "dpsim/simulator.hpp"

namespace {

void RunScenario(benchmark::State& state, const char* file, double simulated_s) {
  const dpsim::Scenario scenario =
      dpsim::LoadScenario(std::string(DPSLAM_SOURCE_DIR) + "/scenarios/" + file);
  double total_simulated_s = 0.0;
  std::size_t scans = 0;
  for (auto _ : state) {
    dpsim::Simulator simulator(scenario, scenario.seed);
    dpsim::SimulationSink sink;
    sink.on_scan = [&](const dpslam::LaserScan& scan, const dpslam::TruePoseReading&) {
      benchmark::DoNotOptimize(scan.ranges_m.data());
      ++scans;
    };
    while (simulator.time_s() < simulated_s && simulator.Step(sink)) {
    }
    total_simulated_s += simulator.time_s();
  }
  state.counters["realtime_x"] = benchmark::Counter(total_simulated_s, benchmark::Counter::kIsRate);
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(scans), benchmark::Counter::kIsRate);
}

void BM_OfficeTour(benchmark::State& state) { RunScenario(state, "office_tour.yaml", 120.0); }
BENCHMARK(BM_OfficeTour)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Loop1Lap(benchmark::State& state) { RunScenario(state, "loop_1lap.yaml", 120.0); }
BENCHMARK(BM_Loop1Lap)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
