// The lost-track detector end to end on a wedged robot (scenarios/stress_wedged.yaml: the
// robot pushes against a wall for about 3 s while its wheels turn, no recovery): `dpslam run`
// exits 3, and both the filter-only verdict in run.json and the verdict with the truth in
// metrics.json (track_lost, track_lost_at_s) and track_health.json date the loss within the first two seconds of the wedge, which is read from the
// truth (the robot all but standing still while it was commanded forward at 0.5 m/s).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dpslam/io/trajectory_io.hpp"
#include "testing/run_dpslam.hpp"

namespace {

TEST(LostTrackScenarioTest, AWedgedRobotIsCaughtWhenItIsWedged) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "dpslam_lost_track_wedged";
  std::filesystem::remove_all(dir);
  const dpslam::testing::CommandResult run = dpslam::testing::RunDpslam(
      std::string("run '") + DPSLAM_SOURCE_DIR + "/scenarios/stress_wedged.yaml' -o '" +
      dir.string() + "' -q");
  ASSERT_EQ(run.exit_code, 3) << run.err;  // its bounds fail: it lost track
  EXPECT_NE(run.err.find("LOST TRACK at "), std::string::npos) << run.err;

  // The wedge: the commanded drive towards the wall starts at 20 s (scenario file); the robot
  // stays at the wall from when it meets it until it backs off at 24.5 s.
  const dpslam::Trajectory truth = dpslam::ReadTum(dir / "truth.tum");
  std::optional<double> wedged_from_s;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double t = truth[i].timestamp_s;
    if (t < 20.5 || t > 24.5) continue;
    const double dt = t - truth[i - 1].timestamp_s;
    const double speed = std::hypot(truth[i].pose.x - truth[i - 1].pose.x,
                                    truth[i].pose.y - truth[i - 1].pose.y) / dt;
    if (speed < 0.1) {  // a fifth of the commanded 0.5 m/s: it slides along the wall at most
      wedged_from_s = truth[i - 1].timestamp_s;
      break;
    }
  }
  ASSERT_TRUE(wedged_from_s) << "the robot never stood still against the wall";

  std::ifstream metrics_in(dir / "metrics.json");
  const nlohmann::json metrics = nlohmann::json::parse(metrics_in);
  EXPECT_EQ(metrics["track_lost"].get<double>(), 1.0);
  const double lost_with_truth_s = metrics["track_lost_at_s"].get<double>();
  EXPECT_GE(lost_with_truth_s, *wedged_from_s - 0.5);
  EXPECT_LE(lost_with_truth_s, *wedged_from_s + 2.0);
  std::ifstream health_in(dir / "track_health.json");
  const nlohmann::json with_truth = nlohmann::json::parse(health_in);
  EXPECT_TRUE(with_truth["truth_used"].get<bool>());
  EXPECT_FALSE(with_truth["error_jump"].is_null());
  EXPECT_DOUBLE_EQ(with_truth["lost_at_s"].get<double>(), lost_with_truth_s);

  std::ifstream run_in(dir / "run.json");
  const nlohmann::json filter_only = nlohmann::json::parse(run_in)["track_health"];
  EXPECT_TRUE(filter_only["lost"].get<bool>());
  EXPECT_FALSE(filter_only["truth_used"].get<bool>());
  const double lost_filter_only_s = filter_only["lost_at_s"].get<double>();
  EXPECT_GE(lost_filter_only_s, *wedged_from_s - 0.5);
  EXPECT_LE(lost_filter_only_s, *wedged_from_s + 2.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
