#include "dpslam/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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

TEST_F(AtomicFileTest, UnwritableFolderThrows) {
  EXPECT_THROW(AtomicOutputFile(dir_ / "missing" / "out.txt"), std::runtime_error);
}

}  // namespace
}  // namespace dpslam
