#pragma once
// Runs the built `dpslam` program from a test (the test target defines DPSLAM_BINARY as
// $<TARGET_FILE:dpslam>) and captures its exit code, stdout and stderr.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dpslam::testing {

struct CommandResult {
  int exit_code = -1;  // -1 when the program did not exit normally
  std::string out;
  std::string err;
};

// The whole content of `path` ("" when it cannot be read).
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `dpslam ARGUMENTS` through the shell (quote paths in `arguments` yourself).
inline CommandResult RunDpslam(const std::string& arguments) {
  static std::atomic<int> counter{0};
  const std::filesystem::path base =
      std::filesystem::temp_directory_path() /
      ("dpslam_cli_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string out_path = base.string() + ".out";
  const std::string err_path = base.string() + ".err";
  const std::string command = std::string("'") + DPSLAM_BINARY + "' " + arguments + " >'" +
                              out_path + "' 2>'" + err_path + "' </dev/null";
  const int status = std::system(command.c_str());
  CommandResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadText(out_path);
  result.err = ReadText(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return result;
}

// A `dpslam` child process started without a shell, so that a test can signal it.
struct Child {
  pid_t pid = -1;
  std::filesystem::path err_path;  // its stderr
};

// Starts `dpslam ARGUMENTS...` with stdin from /dev/null, stdout to /dev/null and stderr to a
// temporary file.
inline Child SpawnDpslam(const std::vector<std::string>& arguments) {
  static std::atomic<int> counter{0};
  Child child;
  child.err_path =
      std::filesystem::temp_directory_path() /
      ("dpslam_child_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".err");
  std::vector<char*> argv;  // built before fork: the child only calls what is safe there
  argv.push_back(const_cast<char*>(DPSLAM_BINARY));
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  const std::string err_path = child.err_path.string();
  child.pid = ::fork();
  if (child.pid == 0) {
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    ::execv(DPSLAM_BINARY, argv.data());
    ::_exit(127);
  }
  return child;
}

// How a child ended: its exit code, or -N when signal N killed it.
inline int WaitForChild(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// True while the child runs (it is not reaped); false once it has ended, with `*result` set as
// WaitForChild does.
inline bool ChildRunning(pid_t pid, int* result) {
  int status = 0;
  if (::waitpid(pid, &status, WNOHANG) == 0) return true;
  *result = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
  return false;
}

}  // namespace dpslam::testing
