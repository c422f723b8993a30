// `dpslam info` end to end: the built program's exit codes and messages (DESIGN.md section 2).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "testing/run_dpslam.hpp"

namespace {

namespace fs = std::filesystem;
using dpslam::testing::ReadText;

dpslam::testing::CommandResult RunInfo(const std::string& arguments) {
  return dpslam::testing::RunDpslam("info " + arguments);
}

TEST(InfoCli, BadLogExitsOneWithFileLineField) {
  const fs::path bad = fs::path(DPSLAM_TEST_DATA_DIR) / "invalid/not_a_number.clf";
  const dpslam::testing::CommandResult r = RunInfo("'" + bad.string() + "'");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("not_a_number.clf:2: range[2]: 'abc' is not a number"), std::string::npos)
      << r.err;
  EXPECT_EQ(RunInfo("/nonexistent/log.clf").exit_code, 1);
  EXPECT_EQ(RunInfo("").exit_code, 2);  // no LOG: bad usage
}

TEST(InfoCli, Loop5Summary) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "dpslam/loop5.log";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const dpslam::testing::CommandResult text = RunInfo("'" + path.string() + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("scans:           551"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("beams per scan:  181\n"), std::string::npos) << text.out;
  const dpslam::testing::CommandResult json = RunInfo("--json '" + path.string() + "'");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json j = nlohmann::json::parse(json.out);
  EXPECT_EQ(j["scans"], 551);
  EXPECT_EQ(j["scans_by_beam_count"]["181"], 551);
  EXPECT_GT(j["odometry_path_m"].get<double>(), 55.0);
  EXPECT_LT(j["odometry_path_m"].get<double>(), 58.0);
  EXPECT_EQ(j["format"], "dpslam-native");
}

TEST(InfoCli, AcesSummary) {
  const fs::path path = fs::path(DPSLAM_SHARED_DATA_DIR) / "carmen/aces-corrected.log.gz";
  if (!fs::exists(path)) GTEST_SKIP() << "no " << path;
  const dpslam::testing::CommandResult r = RunInfo("--json '" + path.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["message_counts"]["FLASER"], 440);
  EXPECT_EQ(j["scans_by_beam_count"]["180"], 440);
  EXPECT_EQ(j["skipped_counts"]["NEFF"], 440);
  EXPECT_EQ(j["gzipped"], true);
}

TEST(InfoCli, SaysWhichBeamsTheFilterUses) {
  // Two FLASER lines of 361 beams (0.5 degrees): the default max_beams 180 takes every second
  // beam over the whole field of view.
  const fs::path path = fs::temp_directory_path() / "dpslam_info_361_beams.clf";
  {
    std::ofstream out(path);
    for (int line = 0; line < 2; ++line) {
      out << "FLASER 361";
      for (int i = 0; i < 361; ++i) out << " 2.5";
      out << " 0 0 0 0 0 0 " << line << " host " << line << "\n";
    }
  }
  const dpslam::testing::CommandResult text = RunInfo("'" + path.string() + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("beams used:      180 of 361 (stride 2, beams 0 to 358): more than "
                          "max_beams 180"),
            std::string::npos)
      << text.out;
  const dpslam::testing::CommandResult json = RunInfo("--json '" + path.string() + "'");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json used = nlohmann::json::parse(json.out)["beams_used_by_default"];
  ASSERT_EQ(used.size(), 1u);
  EXPECT_EQ(used[0]["scan_beams"], 361);
  EXPECT_EQ(used[0]["used"], 180);
  EXPECT_EQ(used[0]["stride"], 2);
  EXPECT_EQ(used[0]["last"], 358);
  EXPECT_EQ(used[0]["reason"], "max_beams");
  fs::remove(path);
}

}  // namespace
