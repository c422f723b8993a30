#pragma once
// The plan of `dpslam sweep` (issue 14): a sweep file names scenarios, seeds and variants; the
// plan is their cross product, each run with its resolved scenario and a hash of its inputs.
//
// Sweep file (YAML; unknown keys are an error naming file, line and key):
//
//   name: particles            # default: the file's stem
//   scenarios: [../tiny_room.yaml, "../stress_*.yaml"]   # relative to this file, globs allowed
//   seeds: [1, 2, 3]           # or {from: 1, to: 10} (inclusive), or {offsets: [0, 100, 200]}
//                              # (added to each scenario's own seed:)
//   filter_seed: same          # the filter's seed: `same` as the run's seed (default) or a
//                              # fixed integer for every run
//   variants:                  # name -> overrides of the scenario (default: one variant
//     p30:  {slam: {filter: {particles: 30, samples: 0}}}            # `default`, no override)
//     p100: {slam: {filter: {particles: 100, samples: 0}}, event_rates: {bump_per_m: 0.01}}
//   compare: [p30, p100]       # paired comparisons: B against A; default: every variant
//                              # against the first
//   threads_per_run: 1         # filter threads of each run (results do not depend on it)
//   slurm: {partition: x, time: "01:00:00", mem: 4G, account: y, qos: z, extra: ["--foo"]}
//
// An override is a partial scenario merged into the scenario file: maps merge key by key, any
// other value replaces the scenario's, and null removes the key (back to its default). The
// seeds go into the scenario's `seed:` and its `slam: {filter: {seed:}}`, so a variant may not
// set `seed`, `name` or `slam.filter.seed`. A relative `world:` in an override is relative to
// the sweep file. Every merged scenario is validated when the plan is made; an override key
// the scenario or its `slam:` block does not know is reported at its line in the sweep file.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace dpslam::cli {

// Resources of one Slurm array task (`#SBATCH` lines); empty values are left out.
struct SlurmResources {
  std::string partition;
  std::string time;  // e.g. "01:00:00"
  std::string mem;   // e.g. "4G"
  std::string account;
  std::string qos;
  std::vector<std::string> extra;  // further `#SBATCH` options, e.g. "--constraint=avx2"
};

struct PlannedRun {
  std::size_t index = 0;
  std::string scenario;       // the scenario's name (folder name)
  std::string scenario_file;  // as found from the sweep file
  std::string variant;
  std::uint64_t seed = 0;         // simulation seed
  std::uint64_t filter_seed = 0;  // the filter's seed
  std::string dir;                // relative to the sweep folder: runs/SCENARIO/VARIANT/seed-N
  std::string input_hash;         // SHA-256 (hex) of the program version and the resolved inputs
  std::map<std::string, double> expect;  // the resolved scenario's bounds
  std::string input_yaml;  // the resolved scenario (DIR/<dir>/input.yaml); not in plan.json
};

struct SweepPlan {
  std::string name;
  std::string sweep_file;  // absolute
  std::string version;     // the program's version
  std::size_t threads_per_run = 1;
  std::vector<std::string> scenarios;  // names, in the order of the sweep file
  std::vector<std::string> variants;   // in the order of the sweep file
  std::vector<std::pair<std::string, std::string>> comparisons;  // (A, B): B against A
  SlurmResources slurm;
  std::vector<PlannedRun> runs;  // scenario-major, then variant, then seed
};

// The resolved scenario of a run, its file name in the run folder.
inline constexpr const char* kRunInputFile = "input.yaml";

// Reads the sweep file and makes the plan: every scenario x variant x seed, each merged,
// validated and hashed. Throws dpslam::InputError naming the sweep file (or the scenario file),
// line and key.
SweepPlan MakePlan(const std::filesystem::path& sweep_file, const std::string& version);

// The hash of a run's inputs: the program version, the resolved scenario text `input_yaml`
// (read as if it were the file `as_path`) and the bytes of its world file and of the world's
// image, if any. Throws InputError when the scenario does not load.
std::string InputHash(const std::string& version, const std::string& input_yaml,
                      const std::filesystem::path& as_path);

// Writes every run's input.yaml (atomically), then `dir`/plan.json.
void WritePlan(const SweepPlan& plan, const std::filesystem::path& dir);

// Reads `dir`/plan.json (input_yaml stays empty). Throws InputError when it is missing or
// malformed.
SweepPlan ReadPlan(const std::filesystem::path& dir);

}  // namespace dpslam::cli
