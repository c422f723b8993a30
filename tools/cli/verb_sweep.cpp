// `dpslam sweep SWEEP.yaml -o DIR`: many runs over scenarios x variants x seeds (issue 14).
//
// The plan (DIR/plan.json, each run's DIR/runs/SCENARIO/VARIANT/seed-N/input.yaml) is made
// first; the local engine (default) then runs what is not done yet with --jobs workers, or the
// Slurm engine writes a job array (DIR/slurm/sweep.sbatch) and submits it. Every run is a real
// `dpslam run` started by `dpslam sweep --run-index I DIR` (sweep_execute.hpp), so both engines
// fill the same folders. Afterwards (or with --collect DIR) results.csv, summary.csv and
// summary.html are written. See sweep_plan.hpp for the sweep file.

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "cli/command_line.hpp"
#include "cli/exit_codes.hpp"
#include "cli/sweep_engines.hpp"
#include "cli/sweep_execute.hpp"
#include "cli/sweep_plan.hpp"
#include "cli/sweep_results.hpp"
#include "cli/verbs.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

struct Args {
  std::string input;
  std::string output;
  std::size_t jobs = 0;
  std::string engine = "local";
  std::size_t array_throttle = 0;
  bool dry_run = false;
  bool collect = false;
  std::optional<std::size_t> run_index;
  bool quiet = false;
};

// Holds DIR/.sweep.lock so that two sweeps never drive one folder at once.
class SweepLock {
 public:
  explicit SweepLock(const fs::path& dir)
      : fd_(::open((dir / ".sweep.lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      throw InputError(dir.string(), 0, "-o", "another dpslam sweep is running in this folder");
    }
  }
  ~SweepLock() { ::close(fd_); }
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  int fd_;
};

// The exit code for the state of the runs: 0 all complete and every bound met, 3 all complete
// with a bound missed, 4 a run failed or has not run.
int ExitCodeOf(const std::vector<RunRecord>& records) {
  bool all_met = true;
  for (const RunRecord& r : records) {
    if (!r.done) return kExitRunsIncomplete;
    all_met = all_met && r.bounds_met.value_or(false);
  }
  return all_met ? kExitOk : kExitExpectationsFailed;
}

int Aggregate(const SweepPlan& plan, const fs::path& dir, bool quiet, const std::string& note) {
  const std::vector<RunRecord> records = CollectRuns(plan, dir);
  WriteAggregates(plan, dir, records);
  std::size_t done = 0, failed = 0, met = 0;
  for (const RunRecord& r : records) {
    done += r.done ? 1 : 0;
    failed += (!r.done && r.outcome) ? 1 : 0;
    met += r.bounds_met.value_or(false) ? 1 : 0;
  }
  if (!quiet) {
    fmt::print(
        "dpslam sweep {}: {} runs: {} complete ({} met every bound), {} failed, {} not run{}\n",
        plan.name, records.size(), done, met, failed, records.size() - done - failed, note);
    fmt::print("  results: {}\n", (dir / "results.csv").string());
    fmt::print("  summary: {}\n", (dir / "summary.html").string());
  }
  for (const RunRecord& r : records) {
    if (!r.done && r.outcome) {
      fmt::print(stderr, "failed: {} ({}, exit code {}); see {}\n", r.run.dir, r.outcome->status,
                 r.outcome->exit_code, (dir / r.run.dir / "stderr.txt").string());
    }
  }
  return ExitCodeOf(records);
}

std::size_t DefaultJobs(std::size_t threads_per_run) {
  const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
  return std::max<std::size_t>(1, cores / std::max<std::size_t>(1, threads_per_run));
}

// Writes the batch script and, unless dry_run, submits it with sbatch.
int RunSlurm(const SweepPlan& plan, const fs::path& dir, const Args& args) {
  const std::vector<std::size_t> pending = PendingRuns(plan, dir);
  const fs::path script_path = dir / "slurm" / "sweep.sbatch";
  fs::create_directories(script_path.parent_path());
  if (pending.empty()) {
    if (!args.quiet)
      fmt::print("dpslam sweep {}: every run is complete, nothing to submit\n", plan.name);
    return Aggregate(plan, dir, args.quiet, "");
  }
  WriteFileAtomically(script_path,
                      SlurmBatchScript(plan, dir, ThisProgram(), pending, args.array_throttle));
  if (args.dry_run) {
    if (!args.quiet) {
      fmt::print("dpslam sweep {}: {} of {} runs pending; batch script (not submitted): {}\n",
                 plan.name, pending.size(), plan.runs.size(), script_path.string());
    }
    return kExitOk;
  }
  const fs::path sbatch_out = dir / "slurm" / "sbatch.out";
  const int pid =
      SpawnChild({"/bin/sh", "-c", "exec sbatch --parsable \"$0\"", script_path.string()},
                 sbatch_out, dir / "slurm" / "sbatch.err");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::ifstream err(dir / "slurm" / "sbatch.err");
    const std::string message(std::istreambuf_iterator<char>(err), {});
    throw InputError(script_path.string(), 0, "--engine slurm",
                     "sbatch failed" + (message.empty() ? std::string() : ": " + message) +
                         " (is Slurm installed and running here?)");
  }
  std::ifstream out(sbatch_out);
  std::string job_id;
  std::getline(out, job_id);
  if (!args.quiet) {
    fmt::print("dpslam sweep {}: submitted {} runs as Slurm job {} ({})\n", plan.name,
               pending.size(), job_id, script_path.string());
    fmt::print("  when it is done: dpslam sweep --collect {}\n", dir.string());
  }
  return kExitOk;
}

int RunSweep(const Args& args) {
  if (args.output.empty()) {
    fmt::print(stderr, "dpslam sweep: -o DIR is required with a sweep file\n");
    return kExitBadUsage;
  }
  const SweepPlan plan = MakePlan(args.input, DPSLAM_VERSION);
  const fs::path dir = args.output;
  fs::create_directories(dir);
  const SweepLock lock(dir);
  WritePlan(plan, dir);
  if (args.engine == "slurm") return RunSlurm(plan, dir, args);

  const std::vector<std::size_t> pending = PendingRuns(plan, dir);
  if (args.dry_run) {
    if (!args.quiet) {
      fmt::print("dpslam sweep {}: {} of {} runs pending (dry run: plan written to {})\n",
                 plan.name, pending.size(), plan.runs.size(), (dir / "plan.json").string());
    }
    return kExitOk;
  }
  const std::size_t jobs = args.jobs > 0 ? args.jobs : DefaultJobs(plan.threads_per_run);
  const LocalEngineResult result = RunLocalEngine(plan, dir, pending, jobs, args.quiet);
  const std::string note = fmt::format(" (ran {}, {} were already complete)", result.attempted,
                                       plan.runs.size() - pending.size());
  const int code = Aggregate(plan, dir, args.quiet, note);
  if (result.interrupted) {
    fmt::print(stderr, "dpslam sweep: interrupted; run the same command again to resume\n");
    return kExitSignalBase + result.stop_signal;
  }
  return code;
}

}  // namespace

VerbMain AddSweepVerb(CLI::App& app) {
  auto args = std::make_shared<Args>();
  CLI::App* command = AddVerb(
      app, "sweep",
      "Run scenarios x variants x seeds (a sweep file) on local workers or a Slurm cluster and "
      "summarise them in DIR/results.csv, DIR/summary.csv and DIR/summary.html",
      "dpslam sweep scenarios/sweeps/fast.yaml -o out/sweep --jobs 2");
  command->footer(command->get_footer() +
                  "  sweep: 3 every run complete but an expect: bound missed, 4 a run failed or "
                  "has not run;\n  an interrupted sweep resumes when run again.\n");
  command
      ->add_option("input", args->input,
                   "sweep file (scenarios/sweeps/*.yaml); with --collect: the sweep folder")
      ->required()
      ->type_name("SWEEP.yaml|DIR");
  command
      ->add_option(
          "-o,--output", args->output,
          WithDefault("sweep folder, resumed when it exists (needed with a sweep file)", "none"))
      ->type_name("DIR");
  command
      ->add_option("-j,--jobs", args->jobs,
                   WithDefault("local worker processes", "cores / the sweep's threads_per_run"))
      ->type_name("N")
      ->check(CountIn(1, 4096));
  command->add_option("--engine", args->engine, WithDefault("local or slurm", "local"))
      ->type_name("ENGINE")
      ->check(CLI::IsMember({"local", "slurm"}));
  command
      ->add_option("--array-throttle", args->array_throttle,
                   WithDefault("slurm: at most N array tasks at once", "0, no limit"))
      ->type_name("N")
      ->check(CountIn(0, 1000000));
  command->add_flag("--dry-run", args->dry_run,
                    "make the plan (and, with slurm, the batch script) but run nothing");
  command->add_flag("--collect", args->collect,
                    "aggregate the runs of an existing sweep folder (e.g. after Slurm)");
  command->add_option("--run-index", args->run_index, "run one run of the plan (internal)")
      ->check(CountIn(0, UINT64_MAX))
      ->group("");
  AddQuiet(*command, args->quiet, "no progress line and no summary");
  return [args]() -> int {
    if (args->run_index) return ExecutePlannedRun(args->input, *args->run_index, args->quiet);
    if (args->collect) {
      const fs::path dir = args->input;
      return Aggregate(ReadPlan(dir), dir, args->quiet, "");
    }
    return RunSweep(*args);
  };
}

}  // namespace dpslam::cli
