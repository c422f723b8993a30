#include "cli/sweep_engines.hpp"

#include <fmt/core.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <map>
#include <thread>

#include "cli/progress.hpp"
#include "cli/sweep_execute.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

// The stop signal of the sweep process (a signal handler can only reach a global).
volatile std::sig_atomic_t g_sweep_stop = 0;

void OnSweepStop(int signal) { g_sweep_stop = signal; }

void InstallSweepStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnSweepStop;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

// Where a local worker's own stderr goes (outside the run folder, which stays the same as under
// Slurm, whose task logs go to DIR/slurm/).
fs::path WorkerLog(const fs::path& dir, const PlannedRun& run) {
  return dir / "logs" / fmt::format("worker-{}.txt", run.index);
}

// A worker that ended without an outcome (killed, or failed before the run) is recorded as a
// failed run with its exit status, unless the sweep is stopping (then the run stays pending).
void RecordLostWorker(const PlannedRun& run, const fs::path& dir, int status) {
  const fs::path run_dir = dir / run.dir;
  const std::optional<RunOutcome> existing = ReadOutcome(run_dir);
  if (existing && existing->input_hash == run.input_hash) return;
  RunOutcome outcome;
  outcome.input_hash = run.input_hash;
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  outcome.status = outcome.signal != 0 ? "crashed" : "failed";
  outcome.stderr_tail = TailOfFile(WorkerLog(dir, run));
  if (outcome.stderr_tail.empty()) outcome.stderr_tail = TailOfFile(run_dir / "stderr.txt");
  WriteOutcome(run_dir, outcome);
}

}  // namespace

std::vector<std::size_t> PendingRuns(const SweepPlan& plan, const std::filesystem::path& dir) {
  std::vector<std::size_t> pending;
  for (const PlannedRun& run : plan.runs) {
    if (!IsRunDone(run, dir)) pending.push_back(run.index);
  }
  return pending;
}

LocalEngineResult RunLocalEngine(const SweepPlan& plan, const std::filesystem::path& dir,
                                 const std::vector<std::size_t>& pending, std::size_t jobs,
                                 bool quiet) {
  InstallSweepStopHandlers();
  const fs::path program = ThisProgram();
  LocalEngineResult result;
  std::map<int, std::size_t> running;  // worker pid -> run index
  std::size_t next = 0;
  fs::create_directories(dir / "logs");
  ProgressLine progress("sweep", "runs", pending.size(), quiet);
  auto detail = [&] { return fmt::format("{} failed, {} running", result.failed, running.size()); };
  bool stopping = false;
  while (next < pending.size() || !running.empty()) {
    if (g_sweep_stop != 0 && !stopping) {
      stopping = true;
      result.interrupted = true;
      result.stop_signal = g_sweep_stop;
      for (const auto& [pid, index] : running) ::kill(pid, SIGTERM);
    }
    while (!stopping && next < pending.size() && running.size() < jobs) {
      const PlannedRun& run = plan.runs[pending[next++]];
      const std::vector<std::string> argv = {program.string(),          "sweep",      "--run-index",
                                             std::to_string(run.index), dir.string(), "-q"};
      const int pid = SpawnChild(argv, "/dev/null", WorkerLog(dir, run));
      running.emplace(pid, run.index);
      ++result.attempted;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const PlannedRun& run = plan.runs[it->second];
      running.erase(it);
      if (IsRunDone(run, dir)) {
        ++result.finished;
      } else if (!stopping) {
        RecordLostWorker(run, dir, status);
        ++result.failed;
      }
      progress.Update(result.finished + result.failed, detail());
      continue;
    }
    if (pid < 0 && errno != EINTR) break;  // no children left
    progress.Update(result.finished + result.failed, detail());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  progress.Finish();
  return result;
}

std::string ArraySpec(const std::vector<std::size_t>& indices, std::size_t throttle) {
  std::string spec;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!spec.empty()) spec += ',';
    spec += j == i ? fmt::format("{}", indices[i]) : fmt::format("{}-{}", indices[i], indices[j]);
    i = j + 1;
  }
  if (throttle > 0) spec += fmt::format("%{}", throttle);
  return spec;
}

namespace {

// A single-quoted shell word.
std::string ShellQuote(const std::string& word) {
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

std::string SlurmBatchScript(const SweepPlan& plan, const std::filesystem::path& dir,
                             const std::filesystem::path& program,
                             const std::vector<std::size_t>& pending, std::size_t throttle) {
  const fs::path folder = fs::absolute(dir).lexically_normal();
  std::string script = "#!/bin/bash\n";
  script += fmt::format("# dpslam sweep {}: one array task per pending run of {}/plan.json\n",
                        plan.name, folder.string());
  script += fmt::format("#SBATCH --job-name=dpslam-{}\n", plan.name);
  script += fmt::format("#SBATCH --array={}\n", ArraySpec(pending, throttle));
  script += fmt::format("#SBATCH --output={}/slurm/task-%a.out\n", folder.string());
  script += "#SBATCH --ntasks=1\n";
  script += fmt::format("#SBATCH --cpus-per-task={}\n", plan.threads_per_run);
  const SlurmResources& r = plan.slurm;
  if (!r.partition.empty()) script += fmt::format("#SBATCH --partition={}\n", r.partition);
  if (!r.time.empty()) script += fmt::format("#SBATCH --time={}\n", r.time);
  if (!r.mem.empty()) script += fmt::format("#SBATCH --mem={}\n", r.mem);
  if (!r.account.empty()) script += fmt::format("#SBATCH --account={}\n", r.account);
  if (!r.qos.empty()) script += fmt::format("#SBATCH --qos={}\n", r.qos);
  for (const std::string& option : r.extra) script += fmt::format("#SBATCH {}\n", option);
  script += fmt::format("exec {} sweep --run-index \"$SLURM_ARRAY_TASK_ID\" {} -q\n",
                        ShellQuote(program.string()), ShellQuote(folder.string()));
  return script;
}

}  // namespace dpslam::cli
