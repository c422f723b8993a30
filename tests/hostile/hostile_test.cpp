// The hostile input suite (issue 13): every row of tests/hostile/cases.tsv (written with its
// files in tests/data/hostile by tests/hostile/make_cases.py) runs the real dpslam binary on one
// hostile input, in a child process with a 1 GiB address-space limit (RLIMIT_AS; not in
// sanitizer builds, whose shadow memory needs more) and a 60 s limit enforced here (a case over
// it is killed and reported as a hang: a liveness check, not a speed assertion). A case passes
// when the program exits normally with the expected code, its stderr (for exit 0: stdout and
// stderr) holds the expected fragment (its parts separated by " ... " in that order), and it
// printed no raw library message (an uncaught
// exception, an assertion, a yaml-cpp, OpenCV or Box2D message).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace dpslam {
namespace {

namespace fs = std::filesystem;

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kLimitAddressSpace = false;
#else
constexpr bool kLimitAddressSpace = true;
#endif
constexpr rlim_t kAddressSpaceBytes = rlim_t{1} << 30;
constexpr auto kTimeLimit = std::chrono::seconds(60);

struct HostileCase {
  std::string name;
  std::string kind;
  int exit_code = 0;
  std::string fragment;
  std::string command;
};

// gtest prints a parameter with this (instead of its bytes).
void PrintTo(const HostileCase& c, std::ostream* out) { *out << c.name; }

// True when the parts of `fragment` between " ... " appear in `text` in that order.
bool ContainsInOrder(const std::string& text, const std::string& fragment) {
  const std::string separator = " ... ";
  std::size_t from = 0;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = fragment.find(separator, begin);
    const std::string part = fragment.substr(begin, end == std::string::npos ? end : end - begin);
    const std::size_t at = text.find(part, from);
    if (at == std::string::npos) return false;
    from = at + part.size();
    if (end == std::string::npos) return true;
    begin = end + separator.size();
  }
}

std::vector<HostileCase> ReadCases() {
  std::vector<HostileCase> cases;
  std::ifstream in(DPSLAM_HOSTILE_TABLE);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    std::string field;
    while (std::getline(row, field, '\t')) fields.push_back(field);
    if (fields.size() != 5) continue;  // CaseTableIsWellFormed reports it
    cases.push_back({fields[0], fields[1], std::stoi(fields[2]), fields[3], fields[4]});
  }
  return cases;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Outcome {
  bool hang = false;
  int signal = 0;  // when killed by a signal
  int exit_code = -1;
  long peak_kb = 0;
  std::string out;
  std::string err;
};

// Runs dpslam with `arguments` (split at spaces) under the limits above.
Outcome RunLimited(const std::vector<std::string>& arguments, const fs::path& scratch) {
  const fs::path out_path = scratch / "stdout";
  const fs::path err_path = scratch / "stderr";
  std::vector<std::string> argv_text = {DPSLAM_BINARY};
  argv_text.insert(argv_text.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    if (kLimitAddressSpace) {
      const rlimit limit{kAddressSpaceBytes, kAddressSpaceBytes};
      setrlimit(RLIMIT_AS, &limit);
    }
    if (!freopen(out_path.c_str(), "w", stdout) || !freopen(err_path.c_str(), "w", stderr) ||
        !freopen("/dev/null", "r", stdin) || chdir(DPSLAM_SOURCE_DIR) != 0) {
      _exit(127);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  Outcome outcome;
  const auto deadline = std::chrono::steady_clock::now() + kTimeLimit;
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, WNOHANG, &usage) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      outcome.hang = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  outcome.peak_kb = usage.ru_maxrss;
  if (!outcome.hang && WIFSIGNALED(status)) outcome.signal = WTERMSIG(status);
  if (!outcome.hang && WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  outcome.out = ReadFile(out_path);
  outcome.err = ReadFile(err_path);
  return outcome;
}

// Messages that only a library, never dpslam itself, prints.
const char* const kRawMessages[] = {"terminate called", "std::bad_alloc", "Assertion", "yaml-cpp:",
                                    "OpenCV",           "cv::",           "libpng",    "what():"};

class Hostile : public ::testing::TestWithParam<HostileCase> {};

TEST_P(Hostile, RefusedCleanlyOrDoneRight) {
  const HostileCase& c = GetParam();
  const fs::path scratch =
      fs::temp_directory_path() / ("dpslam_hostile_" + std::to_string(getpid()) + "_" + c.name);
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  std::string command = Replace(c.command, "{d}", DPSLAM_SOURCE_DIR "/tests/data/hostile");
  command = Replace(command, "{t}", DPSLAM_SOURCE_DIR "/tests/data");
  command = Replace(command, "{r}", DPSLAM_SOURCE_DIR);
  command = Replace(command, "{o}", (scratch / "out").string());
  std::vector<std::string> arguments;
  std::stringstream words(command);
  for (std::string word; words >> word;) arguments.push_back(word);

  const Outcome o = RunLimited(arguments, scratch);
  const std::string seen = o.exit_code == 0 ? o.out + o.err : o.err;
  SCOPED_TRACE("dpslam " + command + "\nstdout: " + o.out.substr(0, 2000) +
               "\nstderr: " + o.err.substr(0, 2000) +
               "\npeak memory: " + std::to_string(o.peak_kb / 1024) + " MiB");
  EXPECT_FALSE(o.hang) << "hang: still running after " << kTimeLimit.count() << " s";
  EXPECT_EQ(o.signal, 0) << "killed by signal " << o.signal;
  EXPECT_EQ(o.exit_code, c.exit_code);
  EXPECT_TRUE(ContainsInOrder(seen, c.fragment)) << "missing: " << c.fragment;
  for (const char* raw : kRawMessages) {
    EXPECT_EQ(o.err.find(raw), std::string::npos) << "a library's own message: " << raw;
  }
  fs::remove_all(scratch);
}

std::string CaseName(const ::testing::TestParamInfo<HostileCase>& info) { return info.param.name; }

INSTANTIATE_TEST_SUITE_P(Cases, Hostile, ::testing::ValuesIn(ReadCases()), CaseName);

TEST(HostileSuite, CaseTableIsWellFormed) {
  std::ifstream in(DPSLAM_HOSTILE_TABLE);
  ASSERT_TRUE(in) << DPSLAM_HOSTILE_TABLE;
  std::string line;
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), '\t'), 4) << line;
  }
  EXPECT_EQ(ReadCases().size(), rows);
  EXPECT_GE(rows, 220u);
}

}  // namespace
}  // namespace dpslam
