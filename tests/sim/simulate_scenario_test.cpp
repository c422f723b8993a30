// Whole scenarios: `dpslam simulate` end to end (exit codes, files) and the loop_5laps log read
// back by the dpslam reader: 181-beam FLASER, ODOM and TRUEPOS lines (issue 3, "Done when").

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "testing/run_dpslam.hpp"

#include "dpsim/scenario.hpp"
#include "dpsim/scenes.hpp"
#include "dpsim/simulation_output.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/trajectory_io.hpp"

namespace {

namespace fs = std::filesystem;
using dpslam::testing::ReadText;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

dpslam::testing::CommandResult RunSimulate(const std::string& arguments) {
  return dpslam::testing::RunDpslam("simulate " + arguments);
}

const fs::path kScenarios = fs::path(DPSLAM_SOURCE_DIR) / "scenarios";

TEST(SimulateCli, WritesEveryFileAndHonoursSeed) {
  const fs::path out = TempDir("dpslam_simulate_out");
  const dpslam::testing::CommandResult r = RunSimulate("'" + (kScenarios / "tiny_room.yaml").string() + "' -o '" +
                               out.string() + "' --sim-seed 99");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed 99"), std::string::npos) << r.out;
  for (const char* name : {"log.clf", "truth.tum", "odometry.tum", "events.csv", "world.pgm",
                           "world.yaml", "truth.relations", "scenario.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  }
  EXPECT_NE(ReadText(out / "scenario.yaml").find("seed: 99"), std::string::npos);
  EXPECT_EQ(ReadText(out / "events.csv").substr(0, 35), "time_s,kind,magnitude,random,detail");
  // The resolved scenario runs again to the same log.
  const fs::path again = TempDir("dpslam_simulate_again");
  ASSERT_EQ(RunSimulate("'" + (out / "scenario.yaml").string() + "' -o '" + again.string() + "' -q")
                .exit_code,
            0);
  EXPECT_EQ(ReadText(out / "log.clf"), ReadText(again / "log.clf"));
  fs::remove_all(out);
  fs::remove_all(again);
}

TEST(SimulateCli, BadInputExitsOneBadUsageTwo) {
  const fs::path bad = fs::path(DPSLAM_TEST_DATA_DIR) / "invalid_scenarios/too_few_beams.yaml";
  const dpslam::testing::CommandResult r = RunSimulate("'" + bad.string() + "' -o " + TempDir("dpslam_never").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("too_few_beams.yaml:4: laser.beams: 1 is outside the allowed range [2, 10000]"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(RunSimulate("").exit_code, 2);
  EXPECT_EQ(RunSimulate("'" + (kScenarios / "tiny_room.yaml").string() + "'").exit_code, 2);  // no -o
}

TEST(ScenarioRun, Loop5LapsLogReadsBack) {
  const dpsim::Scenario scenario = dpsim::LoadScenario(kScenarios / "loop_5laps.yaml");
  const fs::path out = TempDir("dpslam_loop5laps");
  const dpsim::SimulationSummary summary = dpsim::WriteSimulation(scenario, scenario.seed, out);
  EXPECT_NEAR(summary.distance_m, 5 * 52.0, 15.0);
  EXPECT_GT(summary.scans, 2400u);
  EXPECT_LT(summary.scans, 3200u);

  auto reader = dpslam::OpenLog(out / "log.clf");
  std::size_t flaser = 0, odom = 0, truepos = 0, params = 0;
  double max_range = 0.0;
  while (auto record = reader->Next()) {
    if (const auto* scan = std::get_if<dpslam::LaserScan>(&*record)) {
      ASSERT_EQ(scan->size(), 181u);
      EXPECT_EQ(scan->max_range_m, 8.0);
      EXPECT_EQ(scan->robot_T_laser.x, 0.25);
      max_range = std::max(max_range, scan->ranges_m[90]);
      ++flaser;
    } else if (std::holds_alternative<dpslam::OdometryReading>(*record)) {
      ++odom;
    } else if (std::holds_alternative<dpslam::TruePoseReading>(*record)) {
      ++truepos;
    } else {
      ++params;
    }
  }
  EXPECT_EQ(flaser, summary.scans);
  EXPECT_EQ(truepos, summary.scans);
  EXPECT_EQ(odom, summary.odometry_readings);
  EXPECT_GE(params, 2u);
  EXPECT_EQ(max_range, 8.0);  // long corridor views read exactly max range

  const dpslam::Trajectory truth = dpslam::ReadTum(out / "truth.tum");
  const dpslam::Trajectory odometry = dpslam::ReadTum(out / "odometry.tum");
  ASSERT_EQ(truth.size(), summary.scans);
  ASSERT_EQ(odometry.size(), summary.scans);
  // The route stays in the corridors; the odometry drifts away from it (wheel-level errors).
  double worst_drift = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& p = truth[i].pose;
    ASSERT_TRUE(p.x > 0.2 && p.x < 15.8 && p.y > 0.2 && p.y < 13.8) << "scan " << i;
    worst_drift = std::max(worst_drift, std::hypot(p.x - odometry[i].pose.x, p.y - odometry[i].pose.y));
  }
  EXPECT_GT(worst_drift, 0.5);
  // Loop-closure relations exist: every lap comes back to the start.
  const auto relations = dpslam::ReadRelations(out / "truth.relations");
  std::size_t revisits = 0;
  for (const auto& r : relations) revisits += (r.t2_s - r.t1_s > 30.0) ? 1 : 0;
  EXPECT_GT(revisits, 100u);
  fs::remove_all(out);
}

TEST(ScenarioRun, NonFlaserGeometryRoundTripsAsRobotLaser1) {
  dpsim::Scenario scenario =
      dpsim::CommandScenario(dpsim::BoxRoomWorld(6.0, 6.0), {3.0, 3.0, 0.3}, {{0.2, 0.1, 1.0}});
  scenario.laser.beams = 271;
  scenario.laser.fov_deg = 270.0;
  const fs::path out = TempDir("dpslam_robotlaser1");
  dpsim::WriteSimulation(scenario, 1, out);
  auto reader = dpslam::OpenLog(out / "log.clf");
  std::size_t scans = 0;
  while (auto record = reader->Next()) {
    if (const auto* scan = std::get_if<dpslam::LaserScan>(&*record)) {
      EXPECT_EQ(scan->kind, dpslam::LaserMessageKind::kRobotLaser1);
      ASSERT_EQ(scan->size(), 271u);
      EXPECT_NEAR(scan->BeamAngle(0), -0.75 * 3.141592653589793, 1e-9);
      EXPECT_NEAR(scan->BeamAngle(270), 0.75 * 3.141592653589793, 1e-9);
      ++scans;
    }
  }
  EXPECT_EQ(scans, 6u);
  fs::remove_all(out);
}

}  // namespace
