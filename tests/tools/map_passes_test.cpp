// `dpslam map`'s passes over a log whose motion model is learned (issue 11 item 3;
// MotionLearnOptions::passes, tools/cli/map_job.hpp MapLog): the second pass maps the log with
// the model fitted to the first pass's whole path against the odometry, given and not learned.

#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dpslam/filter/motion_fit.hpp"
#include "dpslam/filter/slam_options.hpp"
#include "dpslam/io/log_io.hpp"
#include "dpslam/io/trajectory_io.hpp"
#include "testing/run_dpslam.hpp"

namespace {

namespace fs = std::filesystem;
using dpslam::testing::ReadText;
using dpslam::testing::RunDpslam;

class MapPassesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpslam_map_passes_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path scenario = fs::path(DPSLAM_SOURCE_DIR) / "scenarios" / "tiny_room.yaml";
    ASSERT_EQ(RunDpslam(fmt::format("simulate '{}' -o '{}' -q", scenario.string(),
                                    (dir_ / "sim").string()))
                  .exit_code,
              0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `dpslam map` of the simulated log (a CARMEN log: the unbiased start learns) into `name`,
  // with `config` as its --config when not empty; returns its run.json.
  nlohmann::json Map(const std::string& name, const std::string& config = "") {
    std::string arguments = fmt::format("map '{}' -o '{}' --particles 20 -q", Log().string(),
                                        (dir_ / name).string());
    if (!config.empty()) {
      const fs::path path = dir_ / (name + ".yaml");
      std::ofstream(path) << config;
      arguments += fmt::format(" --config '{}'", path.string());
    }
    const dpslam::testing::CommandResult result = RunDpslam(arguments);
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return nlohmann::json::parse(ReadText(dir_ / name / "run.json"));
  }
  fs::path Log() const { return dir_ / "sim" / "log.clf"; }
  // Whether two outputs (paths under the test's folder) hold the same bytes.
  bool SameBytes(const std::string& a, const std::string& b) const {
    return ReadText(dir_ / a) == ReadText(dir_ / b);
  }

  fs::path dir_;
};

TEST_F(MapPassesTest, TheSecondPassMapsWithTheModelFittedToTheFirstPassPath) {
  const nlohmann::json one = Map("one", "motion: {learn: {passes: 1}}\n");
  const nlohmann::json two = Map("two");

  // One pass: the online learner's updates only.
  EXPECT_EQ(one["motion"]["passes"], 1);
  for (const nlohmann::json& u : one["motion"]["updates"]) EXPECT_EQ(u["kind"], "online");
  // Two passes (the default): the first pass's online updates, then one refit after its last
  // processed scan, and that refit is the model the run ended with.
  EXPECT_EQ(two["motion"]["passes"], 2);
  EXPECT_EQ(two["motion"]["source"], "unbiased");
  const nlohmann::json& updates = two["motion"]["updates"];
  ASSERT_GE(updates.size(), 2u);
  EXPECT_EQ(updates.size(), one["motion"]["updates"].size() + 1);
  const nlohmann::json& refit = updates.back();
  EXPECT_EQ(refit["kind"], "refit");
  EXPECT_EQ(refit["step"], two["scans_processed"]);
  EXPECT_EQ(refit["model"], two["motion"]["final"]);

  // The refit is FitMotionModel over the one-pass run's path (the first pass) against the
  // odometry, between the scans the filter's gate processes.
  std::vector<dpslam::Pose2> odometry;
  const std::unique_ptr<dpslam::LogReader> reader = dpslam::OpenLog(Log());
  while (std::optional<dpslam::LaserScan> scan = dpslam::NextScan(*reader)) {
    ASSERT_TRUE(scan->has_odometry);
    odometry.push_back(scan->odom_T_robot);
  }
  std::vector<dpslam::Pose2> path;
  for (const dpslam::StampedPose& p : dpslam::ReadTum(dir_ / "one" / "trajectory.tum")) {
    path.push_back(p.pose);
  }
  const dpslam::SlamOptions defaults;
  const dpslam::MotionModelOptions expected =
      dpslam::FitMotionModel(dpslam::GatedMotionPairs(odometry, path,
                                                      defaults.filter.gate_distance_m,
                                                      defaults.filter.gate_angle_rad,
                                                      defaults.laser.cells_per_m))
          .model;
  const std::pair<const char*, double> numbers[] = {
      {"mean_c_d", expected.mean_c_d},   {"mean_d_d", expected.mean_d_d},
      {"mean_t_t", expected.mean_t_t},   {"mean_d_t", expected.mean_d_t},
      {"sigma_d_d", expected.sigma_d_d}, {"sigma_t_t", expected.sigma_t_t},
      {"min_sigma_c_cells", expected.min_sigma_c_cells},
      {"min_sigma_t_rad", expected.min_sigma_t_rad}};
  for (const auto& [key, value] : numbers) {
    // The path went through TUM text (17 digits; the heading through a quaternion).
    EXPECT_NEAR(refit["model"][key].get<double>(), value, 1e-7 * (1.0 + std::fabs(value))) << key;
  }
  // The first pass learned (it moved the model away from the unbiased start), and the refit is
  // not that learned model: it is the fit to the whole path.
  EXPECT_NE(one["motion"]["final"], one["motion"]["start"]);
  EXPECT_NE(refit["model"], one["motion"]["final"]);

  // The second pass is the map with the refitted model given: the same bytes.
  std::string given = "motion:\n";
  for (const auto& [key, value] : refit["model"].items()) {
    given += fmt::format("  {}: {:.17g}\n", key, value.get<double>());
  }
  const nlohmann::json with_given = Map("given", given);
  EXPECT_EQ(with_given["motion"]["source"], "given");
  EXPECT_EQ(with_given["motion"]["learn"], false);
  EXPECT_EQ(with_given["motion"]["passes"], 1);
  EXPECT_TRUE(SameBytes("given/trajectory.tum", "two/trajectory.tum"));
  EXPECT_TRUE(SameBytes("given/map.pgm", "two/map.pgm"));
  EXPECT_FALSE(SameBytes("one/trajectory.tum", "two/trajectory.tum"));
}

TEST_F(MapPassesTest, AGivenModelIsMappedOnce) {
  // Numbers given: nothing is learned, so asking for more passes changes nothing.
  const std::string given =
      "motion: {mean_d_d: 1.0, mean_t_t: 1.0, sigma_d_d: 0.05, sigma_t_t: 0.05,\n"
      "         min_sigma_c_cells: 0.2, min_sigma_d_cells: 0.2, min_sigma_t_rad: 0.01";
  const nlohmann::json once = Map("once", given + "}\n");
  const nlohmann::json three = Map("three", given + ", learn: {passes: 3}}\n");
  for (const nlohmann::json* run : {&once, &three}) {
    EXPECT_EQ((*run)["motion"]["source"], "given");
    EXPECT_EQ((*run)["motion"]["passes"], 1);
    EXPECT_TRUE((*run)["motion"]["updates"].empty());
  }
  EXPECT_TRUE(SameBytes("three/trajectory.tum", "once/trajectory.tum"));
}

TEST_F(MapPassesTest, EachFurtherPassRefitsToThePassBefore) {
  const nlohmann::json two = Map("two");
  const nlohmann::json three = Map("three", "motion: {learn: {passes: 3}}\n");
  EXPECT_EQ(three["motion"]["passes"], 3);
  const nlohmann::json& updates = three["motion"]["updates"];
  ASSERT_EQ(updates.size(), two["motion"]["updates"].size() + 1);
  // The first refit is the two-pass run's; the second is fitted to the second pass's path.
  EXPECT_EQ(updates[updates.size() - 2], two["motion"]["updates"].back());
  EXPECT_EQ(updates.back()["kind"], "refit");
  EXPECT_NE(updates.back()["model"], updates[updates.size() - 2]["model"]);
  EXPECT_EQ(three["motion"]["final"], updates.back()["model"]);
}

}  // namespace
