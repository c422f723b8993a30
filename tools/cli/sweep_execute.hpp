#pragma once
// One run of a sweep's plan (issue 14), the same for the local engine's workers and for Slurm
// array tasks: `dpslam sweep --run-index I DIR` takes the run folder's lock, checks the inputs
// against the plan's hash, spawns `dpslam run input.yaml -o RUNDIR -q` (this very program,
// /proc/self/exe) with its stderr in RUNDIR/stderr.txt, and when the run has ended writes
// RUNDIR/outcome.json, atomically and last. A run folder is complete only when outcome.json
// says so for the plan's input hash: an interrupted run never writes it.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep_plan.hpp"

namespace dpslam::cli {

inline constexpr const char* kRunOutcomeFile = "outcome.json";

// What became of a run, as outcome.json records it.
struct RunOutcome {
  std::string input_hash;
  std::vector<std::string> command;  // the dpslam run command line
  int exit_code = -1;                // -1 when killed by a signal
  int signal = 0;                    // the signal that ended it, 0 when it exited
  std::string status;                // see OutcomeStatus
  std::string stderr_tail;           // the last lines of stderr.txt
  double wall_s = 0.0;               // of the whole dpslam run process
  double cpu_s = 0.0;                // user + system of that process
  long peak_memory_kb = 0;           // its maximum resident set
};

// "ok" (exit 0), "bounds_failed" (3: the run is complete, an expect: bound failed),
// "bad_input" (1), "bad_usage" (2), "crashed" (a signal) or "failed" (another exit code).
std::string OutcomeStatus(int exit_code, int signal);

// True for the statuses of a complete run: ok and bounds_failed.
bool IsFinishedStatus(const std::string& status);

// The run's outcome.json, nullopt when absent or unreadable.
std::optional<RunOutcome> ReadOutcome(const std::filesystem::path& run_dir);

// Writes `run_dir`/outcome.json atomically.
void WriteOutcome(const std::filesystem::path& run_dir, const RunOutcome& outcome);

// True when the run is done: outcome.json for this input hash with a finished status, and its
// metrics.json present.
bool IsRunDone(const PlannedRun& run, const std::filesystem::path& sweep_dir);

// The last `max_lines` lines (at most 4000 bytes) of a text file ("" when absent).
std::string TailOfFile(const std::filesystem::path& path, std::size_t max_lines = 20);

// Runs plan run `index` in `sweep_dir` as described above. Returns the run's exit code (0 also
// when the run was already done), 128 + signal when this process was interrupted (no
// outcome.json), and throws InputError when the index is out of range or the inputs no longer
// match the plan's hash. SIGINT and SIGTERM are forwarded to the run.
int ExecutePlannedRun(const std::filesystem::path& sweep_dir, std::size_t index, bool quiet);

// The path of this program (/proc/self/exe resolved).
std::filesystem::path ThisProgram();

// Forks and executes `argv` (argv[0] the program). The child dies with SIGTERM when this
// process dies (PR_SET_PDEATHSIG); its stdout goes to `stdout_path` and its stderr to
// `stderr_path` ("" keeps the parent's). Returns the child's pid; throws std::runtime_error.
int SpawnChild(const std::vector<std::string>& argv, const std::filesystem::path& stdout_path,
               const std::filesystem::path& stderr_path);

}  // namespace dpslam::cli
