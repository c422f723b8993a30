// Nothing stale, nothing half-written (issue 13 item 4; README "Output folders"), with real
// `dpslam` child processes: SIGINT and SIGTERM during a write remove the temporary and exit
// 130 / 143 with the folder marked incomplete; a rerun after SIGKILL removes the leftover
// temporary; inputs of an incomplete folder are refused; a reused folder loses the outputs the
// new run would leave stale; a full disk and an unwritable folder are named.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/output_folder.hpp"
#include "dpslam/io/atomic_file.hpp"
#include "testing/run_dpslam.hpp"

namespace {

namespace fs = std::filesystem;
using dpslam::cli::kIncompleteMarker;
using dpslam::testing::Child;
using dpslam::testing::ChildRunning;
using dpslam::testing::CommandResult;
using dpslam::testing::ReadText;
using dpslam::testing::RunDpslam;
using dpslam::testing::SpawnDpslam;
using dpslam::testing::WaitForChild;

const std::string kLoop5 = std::string(DPSLAM_SHARED_DATA_DIR) + "/dpslam/loop5.log";
// A simulation long enough to be caught while it writes log.clf.
const std::string kLongScenario = "scenarios/loop_25laps.yaml";

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("dpslam_fault_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<std::string> TemporariesIn(const fs::path& dir) {
  std::vector<std::string> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) found.push_back(name);
  }
  return found;
}

// Waits until `path` exists while the child runs; false when the child ended first (then
// `*result` holds how).
bool WaitForFile(const Child& child, const fs::path& path, int* result) {
  while (!fs::exists(path)) {
    if (!ChildRunning(child.pid, result)) return false;
    ::usleep(1000);
  }
  return true;
}

class StopSignalTest : public ::testing::TestWithParam<int> {};

TEST_P(StopSignalTest, DuringAWriteLeavesNoTemporaryAndTheFolderMarked) {
  const int signal = GetParam();
  const fs::path dir = TempDir("signal_" + std::to_string(signal));
  const Child child = SpawnDpslam({"simulate", kLongScenario, "-o", dir.string(), "-q"});
  const fs::path temporary = dir / ("log.clf.tmp." + std::to_string(child.pid));
  int result = 0;
  ASSERT_TRUE(WaitForFile(child, temporary, &result))
      << "the simulation ended (" << result << ") before its temporary was seen";
  ASSERT_EQ(::kill(child.pid, signal), 0);
  EXPECT_EQ(WaitForChild(child.pid), 128 + signal);
  EXPECT_NE(ReadText(child.err_path).find("temporary files removed"), std::string::npos);
  fs::remove(child.err_path);
  EXPECT_EQ(TemporariesIn(dir), std::vector<std::string>{});
  EXPECT_FALSE(fs::exists(dir / "log.clf"));
  ASSERT_TRUE(fs::exists(dir / kIncompleteMarker));
  EXPECT_NE(ReadText(dir / kIncompleteMarker).find("dpslam simulate (pid "), std::string::npos);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(SigintAndSigterm, StopSignalTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return param.param == SIGINT ? std::string("Sigint")
                                                       : std::string("Sigterm");
                         });

TEST(FaultTest, ARerunRemovesTheTemporaryOfAKilledProcess) {
  const fs::path dir = TempDir("sigkill");
  const Child child = SpawnDpslam({"simulate", kLongScenario, "-o", dir.string(), "-q"});
  const fs::path temporary = dir / ("log.clf.tmp." + std::to_string(child.pid));
  int result = 0;
  ASSERT_TRUE(WaitForFile(child, temporary, &result)) << result;
  ASSERT_EQ(::kill(child.pid, SIGKILL), 0);
  EXPECT_EQ(WaitForChild(child.pid), -SIGKILL);
  fs::remove(child.err_path);
  EXPECT_TRUE(fs::exists(temporary));  // nothing can clean up after SIGKILL ...
  const CommandResult rerun =
      RunDpslam("simulate scenarios/tiny_room.yaml -q -o '" + dir.string() + "'");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_EQ(TemporariesIn(dir), std::vector<std::string>{});  // ... but the rerun does
  EXPECT_FALSE(fs::exists(dir / kIncompleteMarker));
  EXPECT_TRUE(fs::exists(dir / "log.clf"));
  fs::remove_all(dir);
}

TEST(FaultTest, AnInterruptedMapIsRefusedAsInputUntilItIsRerun) {
  const fs::path dir = TempDir("interrupted_map");
  const std::string map = "map '" + kLoop5 + "' -q --particles 5 -o '" + dir.string() + "'";
  ASSERT_EQ(RunDpslam(map + " --max-scans 20").exit_code, 0);
  const std::string eval = "eval -q --estimate '" + (dir / "trajectory.tum").string() +
                           "' --truth '" + (dir / "trajectory.tum").string() + "'";
  ASSERT_EQ(RunDpslam(eval).exit_code, 0);

  const Child child = SpawnDpslam({"map", kLoop5, "-q", "--particles", "5", "-o", dir.string()});
  int result = 0;
  // The marker is rewritten by the new run: wait for its pid.
  const std::string mine = "(pid " + std::to_string(child.pid) + ")";
  while (ReadText(dir / kIncompleteMarker).find(mine) == std::string::npos) {
    ASSERT_TRUE(ChildRunning(child.pid, &result)) << "map ended (" << result << ") too soon";
    ::usleep(1000);
  }
  ASSERT_EQ(::kill(child.pid, SIGTERM), 0);
  EXPECT_EQ(WaitForChild(child.pid), 143);
  fs::remove(child.err_path);

  const CommandResult refused = RunDpslam(eval);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("trajectory.tum: its folder is incomplete"), std::string::npos)
      << refused.err;
  ASSERT_EQ(RunDpslam(map + " --max-scans 20").exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / kIncompleteMarker));
  EXPECT_EQ(RunDpslam(eval).exit_code, 0);
  fs::remove_all(dir);
}

TEST(FaultTest, AReusedFolderLosesWhatTheNewRunWouldLeaveStale) {
  const fs::path dir = TempDir("reused");
  const CommandResult run = RunDpslam(
      "run scenarios/tiny_room.yaml --max-scans 5 --particles 5 "
      "-q -o '" +
      dir.string() + "'");
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 3) << run.err;
  // Every file a run writes has a stage, so that a later verb knows what it makes stale.
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    EXPECT_TRUE(dpslam::cli::StageOfOutput(entry.path().filename().string()).has_value())
        << entry.path() << " is written by run but unknown to output_folder.cpp";
  }
  ASSERT_TRUE(fs::exists(dir / "metrics.json"));
  ASSERT_TRUE(fs::exists(dir / "report.html"));
  ASSERT_TRUE(fs::exists(dir / "errors.png"));
  dpslam::WriteFileAtomically(dir / "notes.txt", "mine");

  const CommandResult map = RunDpslam("map '" + (dir / "log.clf").string() +
                                      "' --max-scans 5 --particles 5 -q -o '" + dir.string() + "'");
  ASSERT_EQ(map.exit_code, 0) << map.err;
  for (const char* gone :
       {"metrics.json", "report.html", "errors.png", "trajectories.png", "map_over_truth.png"}) {
    EXPECT_FALSE(fs::exists(dir / gone)) << gone << " left beside the new map";
  }
  for (const char* kept : {"log.clf", "truth.tum", "map.png", "trajectory.tum", "notes.txt"}) {
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  }

  const CommandResult simulate =
      RunDpslam("simulate scenarios/tiny_room.yaml -q -o '" + dir.string() + "'");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  for (const char* gone :
       {"map.pgm", "map.yaml", "map.png", "trajectory.tum", "trajectory.clf", "run.json"}) {
    EXPECT_FALSE(fs::exists(dir / gone)) << gone << " left beside the new log";
  }
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_FALSE(fs::exists(dir / kIncompleteMarker));
  fs::remove_all(dir);
}

TEST(FaultTest, AFullDeviceIsNamed) {
  const CommandResult info = RunDpslam("info '" + kLoop5 + "' -q -o /dev/full");
  EXPECT_EQ(info.exit_code, 1);
  EXPECT_NE(info.err.find("cannot write /dev/full: No space left on device"), std::string::npos)
      << info.err;
}

// Runs `dpslam ARGUMENTS` inside a private mount namespace where `dir` is a 64 KiB tmpfs, then
// lists `dir`/out; false when this machine allows no such namespace.
bool RunOnTinyDisk(const fs::path& dir, const std::string& arguments, CommandResult* result) {
  fs::create_directories(dir);
  if (std::system("unshare -rm true >/dev/null 2>&1") != 0) return false;
  const std::string script = "mount -t tmpfs -o size=64k tmpfs '" + dir.string() +
                             "' || exit 99; '" + DPSLAM_BINARY + "' " + arguments +
                             "; code=\\$?; ls -a '" + dir.string() + "/out'; exit \\$code";
  const fs::path out = dir.string() + ".out", err = dir.string() + ".err";
  const int status = std::system(
      ("unshare -rm sh -c \"" + script + "\" >'" + out.string() + "' 2>'" + err.string() + "'")
          .c_str());
  result->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result->out = ReadText(out);
  result->err = ReadText(err);
  fs::remove(out);
  fs::remove(err);
  return result->exit_code != 99;
}

TEST(FaultTest, AFullDiskIsNamedAndLeavesNoTemporary) {
  const fs::path dir = TempDir("tiny_disk");
  CommandResult r;
  if (!RunOnTinyDisk(dir, "simulate scenarios/tiny_room.yaml -q -o '" + dir.string() + "/out'",
                     &r)) {
    fs::remove_all(dir);
    GTEST_SKIP() << "no user and mount namespaces here (unshare -rm); /dev/full is tested above";
  }
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot write " + dir.string() + "/out/"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": No space left on device"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find(".tmp."), std::string::npos) << r.out;  // the listing of out/
  EXPECT_NE(r.out.find(kIncompleteMarker), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(FaultTest, AnUnwritableFolderIsNamed) {
  const fs::path dir = TempDir("read_only");
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                           fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  // root ignores permissions: then the child runs as nobody.
  const std::string as_nobody = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 "
                                                   "--clear-groups "
                                                 : "";
  const std::string command = as_nobody + "'" + DPSLAM_BINARY + "' eval -q --estimate '" +
                              std::string(DPSLAM_TEST_DATA_DIR) + "/eval/truth.tum' --truth '" +
                              std::string(DPSLAM_TEST_DATA_DIR) + "/eval/truth.tum' -o '" +
                              (dir / "metrics.json").string() + "' 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
  const int status = ::pclose(pipe);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1) << output;
  EXPECT_NE(output.find("cannot write " + (dir / "metrics.json").string() + ": Permission denied"),
            std::string::npos)
      << output;
  fs::permissions(dir, fs::perms::owner_all);
  fs::remove_all(dir);
}

}  // namespace
