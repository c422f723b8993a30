#pragma once
// What the benchmarks of tools/bench share (issue 12): the fixed inputs (the authors' loop5 log,
// or a scenario simulated into a scratch folder and read back as `dpslam map` reads it), the
// process's peak memory (reset between measurements), power-law fits, and CSV output. Numbers
// go to BENCHMARKS.md, never into tests (DESIGN.md section 7).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/process_usage.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpslam::bench {

// A fixed input: its first `max_scans` scans and the SLAM options that go with it.
struct BenchInput {
  std::string name;
  std::vector<LaserScan> scans;
  SlamOptions options;  // the scenario's slam: block, or the defaults for loop5
  // A scenario's ground truth (truth.tum), one pose per truth sample; empty for loop5.
  std::vector<StampedPose> truth;
};

// `source` is "loop5" (../shared/data/dpslam/loop5.log, default options) or the path of a
// scenario YAML (simulated with its seed, its slam: block as options).
BenchInput LoadBenchInput(const std::string& source, std::size_t max_scans);

// The memory budget of a benchmark's filter: 7/8 of the machine's physical memory (large P
// measures what the default budget of the tools, 4 GiB, refuses: P = 10,000 holds about 16 GB).
std::uint64_t BenchMemoryBudget();

// Resident memory of this process now (VmRSS), in MiB.
double ResidentMiB();
// CPU seconds of the whole process (every thread) so far.
using cli::ProcessCpuSeconds;

// Peak resident memory of this process (VmHWM), in MiB, and a reset of that mark to the current
// resident size (Linux /proc/self/clear_refs), so that each measurement gets its own peak.
double PeakResidentMiB();
void ResetPeakResident();

// Least-squares fit of y = a x^b on log-log axes; returns {a, b}.
struct PowerLaw {
  double a = 0.0;
  double b = 0.0;
};
PowerLaw FitPowerLaw(const std::vector<double>& x, const std::vector<double>& y);

// A CSV table written atomically when `path` is not empty.
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  void AddRow(const std::vector<std::string>& cells) { rows_.push_back(cells); }
  void Write(const std::filesystem::path& path) const;

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// A number as CSV or table text with `digits` significant digits.
std::string Num(double value, int digits = 4);

// The value of `--name=value` among argv, or `fallback`.
std::string FlagValue(int argc, char** argv, const std::string& name, const std::string& fallback);

}  // namespace dpslam::bench
