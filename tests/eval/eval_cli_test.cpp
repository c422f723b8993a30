// Runs the built `dpslam eval` on the fixtures in tests/data/eval/ (made by hand: a 4 m square
// lap plus 2 m, one pose per 0.1 m; the estimate is the truth shifted by (0.03, 0.04) m; the
// odometry drifts 1 cm in x per metre; perturbed.relations has relation 3 off by 0.2 m and
// 1.8 degrees; the map equals the truth raster).

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>

namespace {

const std::string kData = std::string(DPSLAM_TEST_DATA_DIR) + "/eval/";

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

CommandRun RunDpslam(const std::string& arguments) {
  const std::string command = std::string(DPSLAM_BINARY) + " " + arguments + " 2>&1";
  CommandRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), static_cast<int>(buffer.size()), pipe) != nullptr) {
    run.output += buffer.data();
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::filesystem::path TempJson(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("dpslam_eval_cli_test_" + name + ".json");
}

TEST(EvalCliTest, FixturesGiveTheKnownNumbers) {
  const std::filesystem::path json_path = TempJson("all");
  std::filesystem::remove(json_path);
  const CommandRun run = RunDpslam("eval --estimate " + kData + "estimate.tum --truth " + kData +
                            "truth.tum --odometry " + kData + "odometry.tum --relations " + kData +
                            "perturbed.relations --map " + kData + "map.yaml --truth-map " +
                            kData + "world.yaml -o " + json_path.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("ate_rmse_m"), std::string::npos);
  EXPECT_NE(run.output.find("matched 181 truth poses (181 exact, 0 interpolated)"),
            std::string::npos);
  const nlohmann::json m = ReadJson(json_path);
  EXPECT_NEAR(m["ate_rmse_m"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(m["ate_max_m"].get<double>(), 0.05, 1e-9);
  EXPECT_NEAR(m["ate_aligned_rmse_m"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(m["alignment_x_m"].get<double>(), -0.03, 1e-9);
  EXPECT_NEAR(m["alignment_y_m"].get<double>(), -0.04, 1e-9);
  // Odometry error 0.001 k at pose k = 0..180.
  EXPECT_NEAR(m["odometry_ate_max_m"].get<double>(), 0.18, 1e-9);
  EXPECT_NEAR(m["odometry_ate_rmse_m"].get<double>(), 0.01 * std::sqrt(19602.3 / 181.0), 1e-9);
  EXPECT_NEAR(m["ate_ratio_to_odometry"].get<double>(),
              0.05 / (0.01 * std::sqrt(19602.3 / 181.0)), 1e-9);
  EXPECT_NEAR(m["drift_per_100m_odometry"].get<double>(), 1.0, 1e-9);
  // A constant 5 cm error against s = 0.1 k: 100 * 0.05 * sum s / sum s^2.
  EXPECT_NEAR(m["drift_per_100m_slam"].get<double>(), 5.0 * 1629.0 / 19602.3, 1e-9);
  // 18 relations, one off by 0.2 m and 1.8 degrees.
  EXPECT_EQ(m["relations_count"].get<int>(), 18);
  EXPECT_NEAR(m["relations_trans_mean_m"].get<double>(), 0.2 / 18.0, 1e-9);
  EXPECT_NEAR(m["relations_trans_std_m"].get<double>(), 0.2 * std::sqrt(17.0) / 18.0, 1e-9);
  EXPECT_NEAR(m["relations_rot_mean_deg"].get<double>(), 0.1, 1e-9);
  // The lap closes once, and a constant offset has no relative error.
  EXPECT_EQ(m["loop_closure_count"].get<int>(), 1);
  EXPECT_NEAR(m["loop_closure_error_mean_m"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(m["loop_closure_error_max_m"].get<double>(), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(m["map_precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["map_recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["map_f1"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(m["map_ghost_share"].get<double>(), 0.0);
  std::filesystem::remove(json_path);
}

TEST(EvalCliTest, KeysFollowTheInputsGiven) {
  const std::filesystem::path relations_json = TempJson("relations");
  ASSERT_EQ(RunDpslam("eval --quiet --estimate " + kData + "truth.tum --relations " + kData +
                      "truth.relations -o " + relations_json.string())
                .exit_code,
            0);
  const nlohmann::json r = ReadJson(relations_json);
  EXPECT_TRUE(r.contains("relations_trans_mean_m"));
  EXPECT_NEAR(r["relations_trans_mean_m"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(r["relations_rot_mean_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_FALSE(r.contains("ate_rmse_m"));
  std::filesystem::remove(relations_json);

  const std::filesystem::path truth_json = TempJson("truth");
  ASSERT_EQ(RunDpslam("eval --quiet --estimate " + kData + "truth.tum --truth " + kData +
                      "truth.tum -o " + truth_json.string())
                .exit_code,
            0);
  const nlohmann::json t = ReadJson(truth_json);
  EXPECT_FALSE(t.contains("relations_trans_mean_m"));
  EXPECT_DOUBLE_EQ(t["ate_rmse_m"].get<double>(), 0.0);
  EXPECT_TRUE(t["odometry_ate_rmse_m"].is_null());
  EXPECT_TRUE(t["ate_ratio_to_odometry"].is_null());
  EXPECT_TRUE(t["map_f1"].is_null());
  std::filesystem::remove(truth_json);
}

TEST(EvalCliTest, ReportWritesTheHtmlAndPictures) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dpslam_eval_cli_report";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string common = "eval --quiet --estimate " + kData + "estimate.tum --truth " + kData +
                             "truth.tum --odometry " + kData + "odometry.tum --map " + kData +
                             "map.yaml --truth-map " + kData + "world.yaml --report " + dir.string();
  const CommandRun run = RunDpslam(common + " --events " + kData + "events.csv");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const char* name : {"report.html", "trajectories.png", "errors.png", "map_over_truth.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  std::ifstream in(dir / "report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<span class=\"key\">map_f1</span></td><td class=\"num\">1</td>"),
            std::string::npos);
  std::size_t images = 0;
  for (std::size_t at = html.find("data:image/png;base64,"); at != std::string::npos;
       at = html.find("data:image/png;base64,", at + 1)) {
    ++images;
  }
  EXPECT_EQ(images, 3u);
  // An events file with a time that is not a number: exit 1 naming file, line and column.
  const std::filesystem::path bad_events = dir / "bad_events.csv";
  std::ofstream(bad_events) << "time_s,kind,magnitude\n1.0,slip,0.2\nsoon,bump,0.1\n";
  const CommandRun bad = RunDpslam(common + " --events " + bad_events.string());
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("bad_events.csv:3: time_s"), std::string::npos) << bad.output;
  std::filesystem::remove_all(dir);
}

TEST(EvalCliTest, CrispnessFromANativeLog) {
  // Two scans with one return each: one ends in the wall, one 0.5 m short of it.
  const std::filesystem::path json_path = TempJson("crisp");
  const CommandRun run = RunDpslam("eval --quiet --estimate " + kData +
                                   "crisp_estimate.tum --map " + kData + "crisp_map.yaml --log " +
                                   kData + "crisp.log -o " + json_path.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json m = ReadJson(json_path);
  EXPECT_NEAR(m["crispness_m"].get<double>(), 0.25, 1e-9);
  EXPECT_EQ(m["crispness_endpoints"].get<int>(), 2);
  EXPECT_FALSE(m.contains("ate_rmse_m"));
  std::filesystem::remove(json_path);
}

TEST(EvalCliTest, BadFilesExitOneAndBadUsageTwo) {
  const CommandRun bad = RunDpslam("eval --estimate " + kData + "bad.tum --truth " + kData + "truth.tum");
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("bad.tum:6"), std::string::npos) << bad.output;
  const CommandRun missing =
      RunDpslam("eval --estimate " + kData + "nonexistent.tum --truth " + kData + "truth.tum");
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  const CommandRun no_resolution =
      RunDpslam("eval --estimate " + kData + "estimate.tum --truth " + kData + "truth.tum --map " +
                kData + "map_no_resolution.yaml --truth-map " + kData + "world.yaml");
  EXPECT_EQ(no_resolution.exit_code, 1) << no_resolution.output;
  EXPECT_NE(no_resolution.output.find("map_no_resolution.yaml"), std::string::npos);
  EXPECT_NE(no_resolution.output.find("resolution"), std::string::npos);
  EXPECT_EQ(RunDpslam("eval --estimate " + kData + "estimate.tum").exit_code, 2);
  EXPECT_EQ(RunDpslam("eval --estimate " + kData + "estimate.tum --truth " + kData +
                      "truth.tum --map " + kData + "map.yaml")
                .exit_code,
            2);
  EXPECT_EQ(RunDpslam("eval --truth " + kData + "truth.tum").exit_code, 2);
}

}  // namespace
