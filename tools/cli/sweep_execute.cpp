#include "cli/sweep_execute.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cli/exit_codes.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

// The signal state of this process. Signal handlers can only reach globals: the signal that
// asked to stop, and the running child to pass it on to.
volatile std::sig_atomic_t g_stop_signal = 0;
volatile std::sig_atomic_t g_child_pid = 0;

void OnStopSignal(int signal) {
  g_stop_signal = signal;
  if (g_child_pid > 0) ::kill(static_cast<pid_t>(g_child_pid), SIGTERM);
}

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) sigaction(signal, &action, nullptr);
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

double Seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

// Removes everything in the run folder but its input and lock, so that no file of an earlier
// attempt survives into this one.
void CleanRunFolder(const fs::path& run_dir) {
  for (const fs::directory_entry& entry : fs::directory_iterator(run_dir)) {
    const std::string name = entry.path().filename().string();
    if (name == kRunInputFile || name == ".lock") continue;
    fs::remove_all(entry.path());
  }
}

// Holds an exclusive flock on `path` for its lifetime (two attempts at one run never overlap,
// also when an interrupted sweep's worker is still winding down).
class RunLock {
 public:
  explicit RunLock(const fs::path& path)
      : fd_(::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644)) {
    if (fd_ < 0)
      throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
  }
  ~RunLock() { ::close(fd_); }
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  // Waits for the lock; false when a stop signal came first.
  bool Acquire() {
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno != EINTR || g_stop_signal != 0) return false;
    }
    return true;
  }

 private:
  int fd_;
};

}  // namespace

std::string OutcomeStatus(int exit_code, int signal) {
  if (signal != 0) return "crashed";
  switch (exit_code) {
    case 0:
      return "ok";
    case 1:
      return "bad_input";
    case 2:
      return "bad_usage";
    case 3:
      return "bounds_failed";
    default:
      return "failed";
  }
}

bool IsFinishedStatus(const std::string& status) {
  return status == "ok" || status == "bounds_failed";
}

std::optional<RunOutcome> ReadOutcome(const std::filesystem::path& run_dir) {
  const fs::path path = run_dir / kRunOutcomeFile;
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return std::nullopt;
  try {
    const nlohmann::json json = nlohmann::json::parse(ReadText(path));
    if (!json.at("complete").get<bool>()) return std::nullopt;
    RunOutcome outcome;
    outcome.input_hash = json.at("input_hash").get<std::string>();
    outcome.command = json.at("command").get<std::vector<std::string>>();
    outcome.exit_code = json.at("exit_code").get<int>();
    outcome.signal = json.at("signal").get<int>();
    outcome.status = json.at("status").get<std::string>();
    outcome.stderr_tail = json.at("stderr_tail").get<std::string>();
    outcome.wall_s = json.at("wall_s").get<double>();
    outcome.cpu_s = json.at("cpu_s").get<double>();
    outcome.peak_memory_kb = json.at("peak_memory_kb").get<long>();
    return outcome;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void WriteOutcome(const std::filesystem::path& run_dir, const RunOutcome& outcome) {
  nlohmann::ordered_json json;
  json["input_hash"] = outcome.input_hash;
  json["command"] = outcome.command;
  json["exit_code"] = outcome.exit_code;
  json["signal"] = outcome.signal;
  json["status"] = outcome.status;
  json["stderr_tail"] = outcome.stderr_tail;
  json["wall_s"] = outcome.wall_s;
  json["cpu_s"] = outcome.cpu_s;
  json["peak_memory_kb"] = outcome.peak_memory_kb;
  json["complete"] = true;
  WriteFileAtomically(run_dir / kRunOutcomeFile, json.dump(2) + "\n");
}

bool IsRunDone(const PlannedRun& run, const std::filesystem::path& sweep_dir) {
  const fs::path run_dir = sweep_dir / run.dir;
  const std::optional<RunOutcome> outcome = ReadOutcome(run_dir);
  std::error_code error;
  return outcome && outcome->input_hash == run.input_hash && IsFinishedStatus(outcome->status) &&
         fs::is_regular_file(run_dir / "metrics.json", error);
}

std::string TailOfFile(const std::filesystem::path& path, std::size_t max_lines) {
  std::string text = ReadText(path);
  constexpr std::size_t kMaxBytes = 4000;
  if (text.size() > kMaxBytes) text = text.substr(text.size() - kMaxBytes);
  while (!text.empty() && text.back() == '\n') text.pop_back();
  std::size_t start = text.size();
  for (std::size_t lines = 0; start > 0 && lines < max_lines;) {
    --start;
    if (text[start] == '\n' && ++lines == max_lines) {
      ++start;
      break;
    }
  }
  return text.substr(start);
}

std::filesystem::path ThisProgram() { return fs::read_symlink("/proc/self/exe"); }

int SpawnChild(const std::vector<std::string>& argv, const std::filesystem::path& stdout_path,
               const std::filesystem::path& stderr_path) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const std::string out = stdout_path.string(), err = stderr_path.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {  // the child: only async-signal-safe calls until exec
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    auto redirect = [](const std::string& path, int target) {
      if (path.empty()) return;
      const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) ::_exit(127);
      ::dup2(fd, target);
      ::close(fd);
    };
    redirect(out, STDOUT_FILENO);
    redirect(err, STDERR_FILENO);
    ::execv(args[0], args.data());
    constexpr char kMessage[] = "dpslam sweep: cannot execute the program\n";
    [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(127);
  }
  return pid;
}

int ExecutePlannedRun(const std::filesystem::path& sweep_dir, std::size_t index, bool quiet) {
  const SweepPlan plan = ReadPlan(sweep_dir);
  if (index >= plan.runs.size()) {
    throw InputError((sweep_dir / "plan.json").string(), 0, "--run-index",
                     fmt::format("{} is past the plan's {} runs", index, plan.runs.size()));
  }
  if (plan.version != DPSLAM_VERSION) {
    throw InputError(
        (sweep_dir / "plan.json").string(), 0, "version",
        fmt::format("the plan was made by dpslam {}, this is {}", plan.version, DPSLAM_VERSION));
  }
  const PlannedRun& run = plan.runs[index];
  const fs::path run_dir = sweep_dir / run.dir;
  const fs::path input = run_dir / kRunInputFile;
  InstallStopHandlers();
  RunLock lock(run_dir / ".lock");
  if (!lock.Acquire()) return kExitSignalBase + g_stop_signal;
  if (IsRunDone(run, sweep_dir)) {
    if (!quiet) fmt::print(stderr, "{}: already done\n", run.dir);
    return 0;
  }
  if (InputHash(plan.version, ReadText(input), input) != run.input_hash) {
    throw InputError(input.string(), 0, "",
                     "does not match the plan's input hash: the scenario, its world or the plan "
                     "changed; make the plan again (dpslam sweep SWEEP.yaml -o DIR)");
  }
  CleanRunFolder(run_dir);

  RunOutcome outcome;
  outcome.input_hash = run.input_hash;
  outcome.command = {
      ThisProgram().string(), "run", input.string(), "-o",
      run_dir.string(),       "-q",  "--threads",    std::to_string(plan.threads_per_run)};
  const auto start = std::chrono::steady_clock::now();
  const int pid = SpawnChild(outcome.command, "/dev/null", run_dir / "stderr.txt");
  g_child_pid = pid;
  if (g_stop_signal != 0) ::kill(pid, SIGTERM);  // a stop that came before the pid was known
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("wait4: ") + std::strerror(errno));
  }
  g_child_pid = 0;
  outcome.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  outcome.status = OutcomeStatus(outcome.exit_code, outcome.signal);
  // Stopped from outside: a run that finished anyway counts; anything else was interrupted
  // and leaves no outcome, so that it runs again.
  if (g_stop_signal != 0 && !IsFinishedStatus(outcome.status))
    return kExitSignalBase + g_stop_signal;
  outcome.cpu_s = Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
  outcome.peak_memory_kb = usage.ru_maxrss;
  outcome.stderr_tail = TailOfFile(run_dir / "stderr.txt");
  WriteOutcome(run_dir, outcome);
  return outcome.signal != 0 ? kExitSignalBase + outcome.signal : outcome.exit_code;
}

}  // namespace dpslam::cli
