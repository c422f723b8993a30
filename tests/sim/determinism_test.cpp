// Same scenario and seed give byte-identical output; another seed differs (DESIGN.md 4).

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dpsim/random.hpp"
#include "dpsim/scenario.hpp"
#include "dpsim/simulation_output.hpp"
#include "dpsim/simulator.hpp"

namespace dpsim {
namespace {

std::string Hex(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%a ", v);
  return buffer;
}

// Every number the simulator reports, exactly.
std::string Trace(const Scenario& scenario, std::uint64_t seed) {
  std::string trace;
  Simulator simulator(scenario, seed);
  SimulationSink sink;
  sink.on_odometry = [&](const dpslam::OdometryReading& r) {
    trace += "O " + Hex(r.odom_T_robot.x) + Hex(r.odom_T_robot.y) + Hex(r.odom_T_robot.theta) + "\n";
  };
  sink.on_scan = [&](const dpslam::LaserScan& s, const dpslam::TruePoseReading& t) {
    trace += "S ";
    for (double r : s.ranges_m) trace += Hex(r);
    trace += Hex(t.world_T_robot.x) + Hex(t.world_T_robot.y) + Hex(t.world_T_robot.theta) + "\n";
  };
  sink.on_event = [&](const SimEvent& e) { trace += "E " + e.kind + Hex(e.time_s) + "\n"; };
  simulator.Run(sink);
  return trace;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Scenario TinyRoom() { return LoadScenario(std::string(DPSLAM_SOURCE_DIR) + "/scenarios/tiny_room.yaml"); }

TEST(Random, StreamsAreReproducibleAndIndependent) {
  Rng a(42, RandomStream::kLaserNoise), b(42, RandomStream::kLaserNoise);
  Rng c(42, RandomStream::kEncoderLeft), d(43, RandomStream::kLaserNoise);
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.NextU64();
    ASSERT_EQ(x, b.NextU64());
    same_c += x == c.NextU64() ? 1 : 0;
    same_d += x == d.NextU64() ? 1 : 0;
  }
  EXPECT_EQ(same_c, 0);
  EXPECT_EQ(same_d, 0);
}

TEST(Random, NormalSamplerMoments) {
  Rng rng(7, RandomStream::kTest);
  double sum = 0.0, sum_sq = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal(1.0, 2.0);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(sum_sq / n - mean * mean), 2.0, 0.02);
}

TEST(Determinism, SameSeedSameTraceOtherSeedDiffers) {
  Scenario scenario = TinyRoom();
  scenario.event_rates.bump_per_m = 0.3;
  scenario.event_rates.corrupted_scan_per_m = 0.3;
  const std::string first = Trace(scenario, 5);
  EXPECT_EQ(first, Trace(scenario, 5));
  EXPECT_NE(first, Trace(scenario, 6));
}

TEST(Determinism, OutputFolderIsByteIdentical) {
  const Scenario scenario = TinyRoom();
  const auto base = std::filesystem::temp_directory_path() / "dpsim_determinism_test";
  std::filesystem::remove_all(base);
  const SimulationSummary a = WriteSimulation(scenario, 3, base / "a");
  WriteSimulation(scenario, 3, base / "b");
  WriteSimulation(scenario, 4, base / "c");
  EXPECT_GT(a.scans, 30u);
  for (const char* name : {"log.clf", "truth.tum", "odometry.tum", "events.csv", "world.pgm",
                           "world.yaml", "truth.relations", "scenario.yaml"}) {
    const std::string file_a = ReadFile(base / "a" / name);
    EXPECT_FALSE(file_a.empty()) << name;
    EXPECT_EQ(file_a, ReadFile(base / "b" / name)) << name;
  }
  EXPECT_NE(ReadFile(base / "a" / "log.clf"), ReadFile(base / "c" / "log.clf"));
  std::filesystem::remove_all(base);
}

}  // namespace
}  // namespace dpsim
