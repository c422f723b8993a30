#pragma once
// The engines of `dpslam sweep` (issue 14). Both run each pending run of the plan as
// `dpslam sweep --run-index I DIR` (sweep_execute.hpp), so that they fill identical run folders:
// - local: a pool of worker processes on this machine, with a progress line;
// - Slurm: one job-array task per pending run, submitted with sbatch.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/sweep_plan.hpp"

namespace dpslam::cli {

// The plan's runs that are not done (IsRunDone), in plan order.
std::vector<std::size_t> PendingRuns(const SweepPlan& plan, const std::filesystem::path& dir);

struct LocalEngineResult {
  std::size_t attempted = 0;  // runs started
  std::size_t finished = 0;   // of those, complete (ok or bounds failed)
  std::size_t failed = 0;     // of those, failed (outcome.json records why)
  bool interrupted = false;   // SIGINT, SIGTERM or SIGHUP stopped the sweep
  int stop_signal = 0;
};

// Runs `pending` with `jobs` workers at a time. A worker that dies without writing its outcome
// gets one written for it (status "failed", its exit status). On SIGINT, SIGTERM or SIGHUP no
// more runs start, the workers are sent SIGTERM (they stop their runs, which stay pending) and
// the function returns once they have exited.
LocalEngineResult RunLocalEngine(const SweepPlan& plan, const std::filesystem::path& dir,
                                 const std::vector<std::size_t>& pending, std::size_t jobs,
                                 bool quiet);

// The --array value for these run indices: ranges joined by commas ("0-3,7,9-10"), with
// "%throttle" when throttle > 0.
std::string ArraySpec(const std::vector<std::size_t>& indices, std::size_t throttle);

// The batch script of a Slurm job array over `pending`: #SBATCH lines (job name, array,
// per-task output in DIR/slurm/, cpus-per-task = threads per run, the sweep file's
// resources), then `exec PROGRAM sweep --run-index "$SLURM_ARRAY_TASK_ID" DIR -q`.
std::string SlurmBatchScript(const SweepPlan& plan, const std::filesystem::path& dir,
                             const std::filesystem::path& program,
                             const std::vector<std::size_t>& pending, std::size_t throttle);

}  // namespace dpslam::cli
