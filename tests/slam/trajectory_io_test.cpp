// TUM trajectories and relations (DESIGN.md section 3): round trips and the planar convention.

#include "dpslam/io/trajectory_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "dpslam/io/atomic_file.hpp"

namespace dpslam {
namespace {

namespace fs = std::filesystem;

double Uniform(std::mt19937_64& engine, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

class TrajectoryIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           (std::string("dpslam_traj_io_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(TrajectoryIo, TumRoundTripKeepsTimeAndPositionExactlyAndYawToRoundOff) {
  std::mt19937_64 engine(42);
  Trajectory trajectory;
  double t = 1.2e9;
  for (int i = 0; i < 2000; ++i) {
    t += Uniform(engine, 0.0, 0.5);
    trajectory.push_back({t,
                          {Uniform(engine, -1e3, 1e3), Uniform(engine, -1e3, 1e3),
                           Uniform(engine, -std::numbers::pi, std::numbers::pi)}});
  }
  trajectory.push_back({t, {0.0, 0.0, -std::numbers::pi}});  // equal stamps are allowed
  const fs::path path = dir_ / "trajectory.tum";
  {
    AtomicOutputFile out(path);
    WriteTum(out.stream(), trajectory);
    out.Commit();
  }
  const Trajectory read = ReadTum(path);
  ASSERT_EQ(read.size(), trajectory.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].timestamp_s, trajectory[i].timestamp_s);
    EXPECT_EQ(read[i].pose.x, trajectory[i].pose.x);
    EXPECT_EQ(read[i].pose.y, trajectory[i].pose.y);
    EXPECT_NEAR(AngleDifference(read[i].pose.theta, trajectory[i].pose.theta), 0.0, 1e-14);
  }
}

TEST_F(TrajectoryIo, TumLineIsTheStandardLayout) {
  std::ostringstream text;
  WriteTum(text, {{1.5, {2.0, -3.0, std::numbers::pi / 2.0}}});
  std::istringstream in(text.str());
  double t, x, y, z, qx, qy, qz, qw;
  in >> t >> x >> y >> z >> qx >> qy >> qz >> qw;
  EXPECT_EQ(t, 1.5);
  EXPECT_EQ(x, 2.0);
  EXPECT_EQ(y, -3.0);
  EXPECT_EQ(z, 0.0);
  EXPECT_EQ(qx, 0.0);
  EXPECT_EQ(qy, 0.0);
  EXPECT_NEAR(qz, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(qw, std::sqrt(0.5), 1e-15);
}

TEST_F(TrajectoryIo, TumReaderSkipsCommentsAndAcceptsSixDigitQuaternions) {
  const fs::path path = dir_ / "six_digits.tum";
  std::ofstream(path)
      << "# timestamp tx ty tz qx qy qz qw\n\n"
         "0.000000 1.000000 2.000000 0.000000 0.000000 0.000000 0.707107 0.707107\n";
  const Trajectory read = ReadTum(path);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_NEAR(read[0].pose.theta, std::numbers::pi / 2.0, 1e-6);
}

TEST_F(TrajectoryIo, RelationsRoundTripIsBitExact) {
  std::mt19937_64 engine(7);
  std::vector<Relation> relations;
  for (int i = 0; i < 1000; ++i) {
    const double t1 = Uniform(engine, 0.0, 1e4);
    relations.push_back(
        {t1,
         t1 + Uniform(engine, 0.0, 100.0),
         {Uniform(engine, -10, 10), Uniform(engine, -10, 10), Uniform(engine, -3.14, 3.14)}});
  }
  const fs::path path = dir_ / "truth.relations";
  {
    AtomicOutputFile out(path);
    WriteRelations(out.stream(), relations);
    out.Commit();
  }
  const std::vector<Relation> read = ReadRelations(path);
  ASSERT_EQ(read.size(), relations.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].t1_s, relations[i].t1_s);
    EXPECT_EQ(read[i].t2_s, relations[i].t2_s);
    EXPECT_EQ(read[i].motion, relations[i].motion);
  }
}

}  // namespace
}  // namespace dpslam
