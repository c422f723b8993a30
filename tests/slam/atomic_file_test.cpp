#include "dpslam/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace dpslam {
namespace {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("dpslam_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(AtomicFileTest, FileAppearsOnlyAfterCommit) {
  const auto path = dir_ / "out.txt";
  {
    AtomicOutputFile file(path);
    file.stream() << "hello";
    EXPECT_FALSE(std::filesystem::exists(path));
    file.Commit();
  }
  EXPECT_EQ(ReadAll(path), "hello");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), 1);
}

TEST_F(AtomicFileTest, AbandonedFileLeavesNothingAndKeepsTheOldOne) {
  const auto path = dir_ / "out.txt";
  WriteFileAtomically(path, "old");
  {
    AtomicOutputFile file(path);
    file.stream() << "half-written";
  }
  EXPECT_EQ(ReadAll(path), "old");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir_), {}), 1);
}

// The message of the OutputError that writing `content` to `path` throws ("" when none).
std::string WriteError(const std::filesystem::path& path, const std::string& content = "x") {
  try {
    WriteFileAtomically(path, content);
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

// The pid of a process that has exited (a child reaped at once).
pid_t DeadPid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ::waitpid(child, nullptr, 0);
  return child;
}

std::size_t FilesIn(const std::filesystem::path& dir) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST_F(AtomicFileTest, AMissingFolderIsNamedWithTheSystemsReason) {
  const auto path = dir_ / "missing" / "out.txt";
  EXPECT_EQ(WriteError(path), "cannot write " + path.string() + ": No such file or directory");
}

TEST_F(AtomicFileTest, ADirectoryAsTargetIsNamed) {
  std::filesystem::create_directories(dir_ / "out.txt");
  EXPECT_EQ(WriteError(dir_ / "out.txt"),
            "cannot write " + (dir_ / "out.txt").string() + ": is a directory");
  EXPECT_EQ(FilesIn(dir_), 1u);  // no temporary left
}

TEST_F(AtomicFileTest, AFullDeviceSaysSoAndNamesTheTarget) {
  ASSERT_TRUE(std::filesystem::is_character_file("/dev/full"));
  EXPECT_EQ(WriteError("/dev/full", std::string(200000, 'x')),
            "cannot write /dev/full: No space left on device");
  // A device is written directly: no temporary beside it, and it stays a device.
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
  EXPECT_EQ(WriteError("/dev/null", "fine"), "");
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/null"));
}

TEST_F(AtomicFileTest, LiveTemporariesAreRemovedOnRequest) {
  const std::size_t before = LiveTemporaryCount();
  AtomicOutputFile first(dir_ / "a.txt");
  AtomicOutputFile second(dir_ / "b.txt");
  first.stream() << "half";
  EXPECT_EQ(LiveTemporaryCount(), before + 2);
  EXPECT_EQ(FilesIn(dir_), 2u);
  RemoveLiveTemporaries();  // what a signal handler does
  EXPECT_EQ(FilesIn(dir_), 0u);
  second.stream() << "done";
  EXPECT_THROW(second.Commit(), OutputError);  // its temporary is gone
}

TEST_F(AtomicFileTest, ACommittedFileIsNoLongerLive) {
  const std::size_t before = LiveTemporaryCount();
  {
    AtomicOutputFile file(dir_ / "a.txt");
    file.Commit();
    EXPECT_EQ(LiveTemporaryCount(), before);
  }
  EXPECT_EQ(LiveTemporaryCount(), before);
  RemoveLiveTemporaries();
  EXPECT_TRUE(std::filesystem::exists(dir_ / "a.txt"));
}

TEST_F(AtomicFileTest, StaleTemporariesOfDeadProcessesAreRemoved) {
  const std::string dead = std::to_string(DeadPid());
  const std::string alive = std::to_string(::getppid());
  for (const std::string& name : std::vector<std::string>{
           "map.pgm.tmp." + dead, "log.clf.tmp." + dead, "log.clf.tmp." + alive, "notes.tmp.x",
           "notes.tmp.", ".tmp." + dead, "keep.txt"}) {
    WriteFileAtomically(dir_ / name, "left");
  }
  EXPECT_EQ(RemoveStaleTemporaries(dir_, "map.pgm"),
            std::vector<std::filesystem::path>{dir_ / ("map.pgm.tmp." + dead)});
  EXPECT_EQ(RemoveStaleTemporaries(dir_),
            std::vector<std::filesystem::path>{dir_ / ("log.clf.tmp." + dead)});
  EXPECT_TRUE(std::filesystem::exists(dir_ / ("log.clf.tmp." + alive)));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "notes.tmp.x"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / (".tmp." + dead)));
  EXPECT_EQ(FilesIn(dir_), 5u);
}

TEST_F(AtomicFileTest, AWriterRemovesTheStaleTemporaryOfItsTarget) {
  const std::string stale = "out.txt.tmp." + std::to_string(DeadPid());
  WriteFileAtomically(dir_ / stale, "left by a killed writer");
  WriteFileAtomically(dir_ / "out.txt", "new");
  EXPECT_FALSE(std::filesystem::exists(dir_ / stale));
  EXPECT_EQ(ReadAll(dir_ / "out.txt"), "new");
  EXPECT_EQ(FilesIn(dir_), 1u);
}

}  // namespace
}  // namespace dpslam
