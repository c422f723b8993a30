#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "report/html_report.hpp"
#include "report/plots.hpp"

namespace dpslam::report {
namespace {

TEST(Base64Test, KnownVectors) {
  auto encode = [](const std::string& s) {
    return Base64Encode(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
  };
  EXPECT_EQ(encode(""), "");
  EXPECT_EQ(encode("f"), "Zg==");
  EXPECT_EQ(encode("fo"), "Zm8=");
  EXPECT_EQ(encode("foo"), "Zm9v");
  EXPECT_EQ(encode("foob"), "Zm9vYg==");
  EXPECT_EQ(encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(encode("foobar"), "Zm9vYmFy");
  const std::vector<std::uint8_t> high = {0xff, 0xfe, 0x00};
  EXPECT_EQ(Base64Encode(high), "//4A");
}

TEST(BoundsTest, LowerAndUpperBoundsAndMissingMetrics) {
  const std::vector<MetricEntry> metrics = {
      {"ate_rmse_m", 0.04}, {"map_f1", 0.8}, {"loop_closure_count", 3.0}, {"map_recall", {}}};
  const std::map<std::string, double> expect = {{"ate_rmse_m", 0.05},
                                                {"map_f1", 0.9},
                                                {"loop_closure_count_min", 2.0},
                                                {"map_recall", 0.5},
                                                {"drift_per_100m_slam", 1.0}};
  const std::vector<BoundCheck> checks = CheckBounds(metrics, expect);
  ASSERT_EQ(checks.size(), 5u);
  std::map<std::string, BoundCheck> by_key;
  for (const BoundCheck& c : checks) by_key[c.expect_key] = c;
  EXPECT_TRUE(by_key["ate_rmse_m"].pass);
  EXPECT_FALSE(by_key["ate_rmse_m"].lower);
  EXPECT_FALSE(by_key["map_f1"].pass);  // 0.8 < 0.9, a lower bound
  EXPECT_TRUE(by_key["map_f1"].lower);
  EXPECT_EQ(by_key["loop_closure_count_min"].metric, "loop_closure_count");
  EXPECT_TRUE(by_key["loop_closure_count_min"].lower);
  EXPECT_TRUE(by_key["loop_closure_count_min"].pass);
  EXPECT_FALSE(by_key["map_recall"].pass);           // null
  EXPECT_FALSE(by_key["drift_per_100m_slam"].pass);  // missing
  EXPECT_FALSE(AllPass(checks));
  EXPECT_TRUE(AllPass(CheckBounds(metrics, {{"ate_rmse_m", 0.05}})));
  EXPECT_TRUE(AllPass({}));
}

// A loop with a drifting estimate and odometry, for pictures.
struct Scene {
  std::vector<Point2> truth, estimate, odometry;
  std::vector<dpeval::PoseErrorSample> estimate_errors, odometry_errors;
};

Scene MakeScene() {
  Scene s;
  for (int i = 0; i <= 600; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 600.0;
    const double t = 0.2 * i;
    const Point2 p{6.0 * std::cos(a), 4.0 * std::sin(a)};
    s.truth.push_back(p);
    const Point2 e{p.x + 0.05 * std::sin(3 * a), p.y + 0.03 * std::cos(2 * a)};
    const Point2 o{p.x + 0.004 * i, p.y - 0.002 * i + (i > 300 ? 0.4 : 0.0)};
    s.estimate.push_back(e);
    s.odometry.push_back(o);
    s.estimate_errors.push_back({t, std::hypot(e.x - p.x, e.y - p.y), 0.01 * std::sin(a)});
    s.odometry_errors.push_back({t, std::hypot(o.x - p.x, o.y - p.y), 0.0005 * i});
  }
  return s;
}

bool IsPng(const std::vector<std::uint8_t>& bytes) {
  return bytes.size() > 8 && bytes[0] == 0x89 && bytes[1] == 'P' && bytes[2] == 'N' &&
         bytes[3] == 'G';
}

OccupancyImage Room(double resolution_m, double shift_m) {
  OccupancyImage room;
  room.resolution_m = resolution_m;
  room.width = static_cast<int>(std::lround(16.0 / resolution_m));
  room.height = static_cast<int>(std::lround(12.0 / resolution_m));
  room.origin_x_m = -8.0 + shift_m;
  room.origin_y_m = -6.0;
  room.pixels.assign(static_cast<std::size_t>(room.width) * room.height, OccupancyImage::kFree);
  const int border = static_cast<int>(std::lround(0.5 / resolution_m));
  for (int r = 0; r < room.height; ++r) {
    for (int c = 0; c < room.width; ++c) {
      const bool wall = (c == border || c == room.width - 1 - border || r == border ||
                         r == room.height - 1 - border);
      const bool outside =
          c < border || c > room.width - 1 - border || r < border || r > room.height - 1 - border;
      room.pixels[static_cast<std::size_t>(r) * room.width + c] =
          wall ? OccupancyImage::kOccupied : outside ? OccupancyImage::kUnknown
                                                     : OccupancyImage::kFree;
    }
  }
  return room;
}

TEST(ReportTest, PicturesAreDrawnAndTheHtmlEmbedsThemWithTheTable) {
  const Scene scene = MakeScene();
  const std::vector<PlotPath> paths = {{"truth", scene.truth, kTruthColour},
                                       {"estimate", scene.estimate, kEstimateColour},
                                       {"odometry", scene.odometry, kOdometryColour}};
  const std::vector<std::uint8_t> trajectories = DrawTrajectoriesPng(paths, "Trajectories");
  const std::vector<std::uint8_t> errors = DrawErrorOverTimePng(
      {{"estimate", scene.estimate_errors, kEstimateColour},
       {"odometry", scene.odometry_errors, kOdometryColour}},
      {{30.0, "slip"}, {60.2, "bump"}, {90.0, "slip"}}, "Error over time");
  const OccupancyImage truth = Room(0.05, 0.0);
  const OccupancyImage estimate = Room(1.0 / 35.0, 0.12);  // finer cells, walls 12 cm off
  const std::vector<std::uint8_t> overlay =
      DrawMapOverTruthPng(estimate, truth, Pose2{}, {{"estimate", scene.estimate, kEstimateColour}});
  EXPECT_TRUE(IsPng(trajectories));
  EXPECT_TRUE(IsPng(errors));
  EXPECT_TRUE(IsPng(overlay));

  // Kept for looking at: $TMPDIR/dpslam_report_test/.
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "dpslam_report_test";
  std::filesystem::create_directories(out);
  WritePngFile(out / "trajectories.png", trajectories);
  WritePngFile(out / "errors.png", errors);
  WritePngFile(out / "overlay.png", overlay);

  ReportInputs inputs;
  inputs.scenario_name = "loop <small> & quick";
  inputs.facts = {{"seed", "7"}};
  inputs.metrics = {{"ate_rmse_m", 0.0412}, {"map_f1", 0.93}, {"map_recall", std::nullopt}};
  inputs.expect = {{"ate_rmse_m", 0.05}, {"map_f1", 0.95}, {"drift_per_100m_slam", 2.0}};
  inputs.figures = {{"Trajectories", "truth, estimate, odometry", trajectories,
                     {"ate_rmse_m"}, "trajectories.png"},
                    {"Error over time", "rare events dashed", errors, {}, "errors.png"},
                    {"Map over truth", "", overlay, {"map_f1", "map_recall"}, ""}};
  const std::string html = RenderReportHtml(inputs);
  WriteReportFiles(out, inputs);
  EXPECT_TRUE(std::filesystem::exists(out / "trajectories.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "errors.png"));
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_NE(html.find("loop &lt;small&gt; &amp; quick"), std::string::npos);
  EXPECT_EQ(html.find("<small>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>ate_rmse_m</td><td class=\"num\">0.0412</td><td class=\"num\">"
                      "&le; 0.05</td><td><span class=\"pass\">pass</span></td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>map_f1</td><td class=\"num\">0.93</td><td class=\"num\">&ge; "
                      "0.95</td><td><span class=\"fail\">FAIL</span></td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>map_recall</td><td class=\"num\">n/a</td>"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>drift_per_100m_slam</td><td class=\"num\">missing</td>"),
            std::string::npos);
  EXPECT_NE(html.find("2 of 3 expectations failed"), std::string::npos);
  // The figures' own tables repeat their metrics with the bounds: ate_rmse_m twice in all.
  const std::string ate_row = "<tr><td>ate_rmse_m</td><td class=\"num\">0.0412</td>";
  const std::size_t first = html.find(ate_row);
  ASSERT_NE(first, std::string::npos);
  EXPECT_NE(html.find(ate_row, first + 1), std::string::npos);
  for (const auto* png : {&trajectories, &errors, &overlay}) {
    EXPECT_NE(html.find("src=\"data:image/png;base64," + Base64Encode(*png) + "\""),
              std::string::npos);
  }
  // Self-contained: nothing is fetched.
  EXPECT_EQ(html.find("http"), std::string::npos);
  std::ifstream written(out / "report.html");
  std::stringstream content;
  content << written.rdbuf();
  EXPECT_EQ(content.str(), html);
}

}  // namespace
}  // namespace dpslam::report
