#include "bench/bench_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cli/slam_config.hpp"
#include "dpsim/scenario.hpp"
#include "dpsim/simulation_output.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/memory_budget.hpp"

namespace dpslam::bench {

BenchInput LoadBenchInput(const std::string& source, std::size_t max_scans) {
  BenchInput input;
  std::filesystem::path log;
  if (source == "loop5") {
    input.name = "loop5";
    log = std::filesystem::path(DPSLAM_SHARED_DATA_DIR) / "dpslam" / "loop5.log";
  } else {
    const dpsim::Scenario scenario = dpsim::LoadScenario(source);
    input.name = scenario.name;
    input.options = cli::ParseSlamConfigYaml(scenario.slam_config_yaml, source);
    const auto dir = std::filesystem::temp_directory_path() /
                     ("dpslam_bench_" + scenario.name + "_" + std::to_string(::getpid()));
    dpsim::WriteSimulation(scenario, scenario.seed, dir);
    log = dir / "log.clf";
    input.truth = ReadTum(dir / "truth.tum");
  }
  auto reader = OpenLog(log);
  while (input.scans.size() < max_scans) {
    auto scan = NextScan(*reader);
    if (!scan) break;
    input.scans.push_back(std::move(*scan));
  }
  if (source != "loop5") std::filesystem::remove_all(log.parent_path());
  return input;
}

namespace {

// A "Vm...:" line of /proc/self/status in MiB (0 if missing).
double StatusMiB(const std::string& field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind(field, 0) == 0) return std::stod(line.substr(field.size())) / 1024.0;
  }
  return 0.0;
}

}  // namespace

double PeakResidentMiB() { return StatusMiB("VmHWM:"); }
double ResidentMiB() { return StatusMiB("VmRSS:"); }

std::uint64_t BenchMemoryBudget() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page_bytes = sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page_bytes <= 0) return kDefaultMaxMemoryBytes;
  // FilterOptions::Validate allows at most 1 TiB.
  const std::uint64_t physical =
      static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page_bytes);
  return std::min(physical / 8 * 7, std::uint64_t{1} << 40);
}

void ResetPeakResident() {
  std::ofstream clear("/proc/self/clear_refs");
  clear << "5";
}

PowerLaw FitPowerLaw(const std::vector<double>& x, const std::vector<double>& y) {
  const auto n = static_cast<double>(x.size());
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]);
    const double ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  PowerLaw fit;
  fit.b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  fit.a = std::exp((sy - fit.b * sx) / n);
  return fit;
}

void CsvTable::Write(const std::filesystem::path& path) const {
  if (path.empty()) return;
  std::ostringstream out;
  for (std::size_t i = 0; i < columns_.size(); ++i) out << (i ? "," : "") << columns_[i];
  out << "\n";
  for (const auto& row : rows_) {
    for (std::size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
    out << "\n";
  }
  WriteFileAtomically(path, out.str());
}

std::string Num(double value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << value;
  return out.str();
}

std::string FlagValue(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(prefix, 0) == 0) return arg.substr(prefix.size());
  }
  return fallback;
}

}  // namespace dpslam::bench
