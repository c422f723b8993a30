#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "dpslam/error.hpp"
#include "report/html_report.hpp"
#include "report/map_image.hpp"
#include "report/metric_catalog.hpp"
#include "report/plots.hpp"
#include "report/run_stats.hpp"
#include "report/verdict.hpp"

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
  const std::vector<PlotPath> paths = {{"truth", scene.truth, kTruthColour, kTruthThickness},
                                       {"estimate", scene.estimate, kEstimateColour},
                                       {"odometry", scene.odometry, kOdometryColour}};
  const std::vector<PlacedMark> marks = {{{6.0, 0.0}, "bump"}, {{0.0, 4.0}, "lost"},
                                         {{-6.0, 0.0}, "contact"}};
  const std::vector<std::uint8_t> trajectories = DrawTrajectoriesPng(paths, marks, "Trajectories");
  auto series = [](const std::string& label, const std::vector<dpeval::PoseErrorSample>& samples,
                   Rgb colour) {
    TimeSeries s{label, {}, {}, colour, 2};
    for (const auto& e : samples) s.t_s.push_back(e.timestamp_s), s.values.push_back(e.position_error_m);
    return s;
  };
  TimeMarks time_marks;
  time_marks.events = {{30.0, "wheel_slip"}, {60.2, "bump"}, {90.0, "wheel_slip"}};
  for (int i = 0; i < 40; ++i) time_marks.events.push_back({1.5 * i, "contact"});  // as ticks
  time_marks.collapses_s = {{60.2, 62.0}};
  time_marks.lost_at_s = 60.2;
  const std::vector<std::uint8_t> errors = DrawTimePanelsPng(
      {{"estimate position error [m]", {series("estimate", scene.estimate_errors, kEstimateColour)}},
       {"odometry position error [m]", {series("odometry", scene.odometry_errors, kOdometryColour)}},
       {"survivors (log)", {series("odometry", scene.odometry_errors, kOdometryColour)}, true}},
      time_marks, "Error over time");
  const OccupancyImage truth = Room(0.05, 0.0);
  const OccupancyImage estimate = Room(1.0 / 35.0, 0.12);  // finer cells, walls 12 cm off
  const std::vector<std::uint8_t> overlay = DrawMapOverTruthPng(
      estimate, truth, Pose2{}, {{"estimate", scene.estimate, kEstimateColour}}, marks);
  EXPECT_TRUE(IsPng(trajectories));
  EXPECT_TRUE(IsPng(errors));
  EXPECT_TRUE(IsPng(overlay));
  EXPECT_TRUE(IsPng(DrawMapPng(estimate, {{{Pose2{0, 0, 0}, Pose2{1, 1, 0}}}})));
  EXPECT_TRUE(IsPng(DrawMapPng(OccupancyImage{}, {})));  // an empty map still gives a picture

  // Kept for looking at: $TMPDIR/dpslam_report_test/.
  const std::filesystem::path out = std::filesystem::temp_directory_path() / "dpslam_report_test";
  std::filesystem::create_directories(out);
  WritePngFile(out / "errors.png", errors);
  WritePngFile(out / "overlay.png", overlay);

  ReportInputs inputs;
  inputs.scenario_name = "loop <small> & quick";
  inputs.facts = {{"seed", "7"}};
  inputs.metrics = {{"map_f1", 0.93}, {"ate_rmse_m", 0.0412}, {"map_recall", std::nullopt}};
  inputs.expect = {{"ate_rmse_m", 0.05}, {"map_f1", 0.95}, {"drift_per_100m_slam", 2.0}};
  inputs.main_figures = {{"Map over truth", "", overlay, ""},
                         {"Trajectories", "truth, estimate, odometry", trajectories,
                          "trajectories.png"}};
  inputs.figures = {{"Error over time", "rare events dashed", errors, "errors.png"}};
  const std::string html = RenderReportHtml(inputs);
  WriteReportFiles(out, inputs);
  EXPECT_TRUE(std::filesystem::exists(out / "trajectories.png"));
  EXPECT_TRUE(std::filesystem::exists(out / "errors.png"));
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_NE(html.find("loop &lt;small&gt; &amp; quick"), std::string::npos);
  EXPECT_EQ(html.find("<small>"), std::string::npos);
  // One table, grouped, readable names with the key small beside them and meanings on hover.
  EXPECT_NE(html.find("<tr title=\"root mean square distance from estimate to truth at every "
                      "scan, in the map frame\"><td>Position error, RMS <span class=\"key\">"
                      "ate_rmse_m</span></td><td class=\"num\">0.0412 <span class=\"unit\">m"
                      "</span></td><td class=\"num\">&le; 0.05</td><td><span class=\"pass\">"
                      "pass</span></td></tr>"),
            std::string::npos)
      << html.substr(0, 4000);
  EXPECT_NE(html.find("<td>Map F1 <span class=\"key\">map_f1</span></td><td class=\"num\">0.93"
                      "</td><td class=\"num\">&ge; 0.95</td><td><span class=\"fail\">FAIL"),
            std::string::npos);
  EXPECT_NE(html.find("<span class=\"key\">map_recall</span></td><td class=\"num\">n/a</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<span class=\"key\">drift_per_100m_slam</span></td><td class=\"num\">"
                      "missing"),
            std::string::npos);
  const std::size_t trajectory_group = html.find("<tr class=\"group\"><th colspan=\"4\">trajectory");
  const std::size_t map_group = html.find("<tr class=\"group\"><th colspan=\"4\">map<");
  ASSERT_NE(trajectory_group, std::string::npos);
  ASSERT_NE(map_group, std::string::npos);
  EXPECT_LT(trajectory_group, map_group);  // groups in order, whatever the metrics' order
  EXPECT_LT(html.find("ate_rmse_m</span>"), html.find("map_f1</span>"));
  EXPECT_EQ(html.find("ate_rmse_m</span>", html.find("ate_rmse_m</span>") + 1), std::string::npos)
      << "the table is not repeated";
  // The verdict first, before the pictures: no health assessed here.
  const std::size_t verdict = html.find("<div class=\"verdict fail\"><div class=\"headline\">FAIL: "
                                        "2 of 3 bounds missed</div>");
  ASSERT_NE(verdict, std::string::npos);
  EXPECT_LT(verdict, html.find("data:image/png"));
  EXPECT_LT(html.find("<div class=\"pair\">"), html.find("<table class=\"metrics\">"));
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

// The benchmark's log-log plot: a picture for measured rows with their fit, for no rows, and for
// rows that a log axis cannot show (zero, negative, NaN: left out, not a crash).
TEST(ReportTest, LogLogPlotDrawsRowsAndSkipsWhatALogAxisCannotShow) {
  const XySeries rows{
      "threads all", {50, 100, 200, 500}, {20.0, 41.0, 85.0, 230.0}, {31, 119, 180}};
  const XySeries fit{"fit", {50, 500}, {19.0, 225.0}, {31, 119, 180}, true};
  const std::vector<std::uint8_t> png = DrawLogLogPng({rows, fit}, "P", "ms", "cost against P");
  EXPECT_TRUE(IsPng(png));
  EXPECT_TRUE(IsPng(DrawLogLogPng({}, "P", "ms", "no rows")));
  const XySeries odd{"odd", {0.0, -3.0, 10.0, std::nan("")}, {1.0, 2.0, 0.0, 5.0}, {0, 0, 0}};
  EXPECT_TRUE(IsPng(DrawLogLogPng({odd}, "P", "ms", "nothing drawable")));
  EXPECT_TRUE(IsPng(DrawLogLogPng({odd, rows}, "P", "ms", "some drawable")));
  // The fit changes the picture.
  EXPECT_NE(DrawLogLogPng({rows}, "P", "ms", "cost against P"), png);
}

TEST(MetricCatalogTest, EveryGroupHasItsMetricsAndUnknownKeysGoLast) {
  EXPECT_EQ(DescribeMetric("ate_rmse_m").group, "trajectory");
  EXPECT_EQ(DescribeMetric("ate_rmse_m").unit, "m");
  EXPECT_EQ(DescribeMetric("relations_rot_mean_deg").group, "relations");
  EXPECT_EQ(DescribeMetric("relations_rot_mean_deg").unit, "deg");
  EXPECT_EQ(DescribeMetric("loop_closure_error_max_m").group, "loop closure");
  EXPECT_EQ(DescribeMetric("drift_per_100m_slam").group, "drift");
  EXPECT_EQ(DescribeMetric("map_ghost_share").group, "map");
  EXPECT_EQ(DescribeMetric("track_lost").group, "track");
  EXPECT_FALSE(DescribeMetric("map_f1").meaning.empty());
  const MetricInfo unknown = DescribeMetric("something_new");
  EXPECT_EQ(unknown.group, "other");
  EXPECT_EQ(unknown.name, "something_new");
  const std::vector<MetricEntry> grouped =
      GroupMetrics({{"something_new", 1.0}, {"map_f1", 0.9}, {"drift_per_100m_slam", 1.0},
                    {"ate_max_m", 0.1}, {"ate_rmse_m", 0.05}, {"track_lost", 0.0}});
  std::vector<std::string> keys;
  for (const MetricEntry& m : grouped) keys.push_back(m.first);
  EXPECT_EQ(keys, (std::vector<std::string>{"track_lost", "ate_max_m", "ate_rmse_m",
                                            "drift_per_100m_slam", "map_f1", "something_new"}));
}

// A track health with one episode at 60.2 s, lost or held.
dpeval::TrackHealth Health(bool lost, bool truth) {
  dpeval::TrackHealth h;
  h.truth_used = truth;
  dpeval::CollapseEpisode e;
  e.first = 300;
  e.last = 324;
  e.start_time_s = 60.2;
  e.end_time_s = 65.0;
  e.first_scan = 301;
  e.reference_log_weight = -38.0;
  e.worst_log_weight = -386.0;
  e.distinct_before = 25;
  e.fewest_distinct = 1;
  e.fewest_survivors = 1;
  e.survivors_of = 300;
  e.collapsed_iterations = 25;
  e.long_collapse = true;
  h.episodes = {e};
  if (lost) {
    h.lost = true;
    h.lost_at_s = 60.2;
    h.cause = 0;
    if (truth) h.error_jump = dpeval::ErrorJump{60.0, 70.0, 0.04, 0.30};
  }
  return h;
}

TEST(VerdictTest, MetFailedAndLost) {
  const std::vector<MetricEntry> metrics = {{"ate_rmse_m", 0.56}, {"map_f1", 0.99}};
  const std::vector<BoundCheck> met = CheckBounds(metrics, {{"map_f1", 0.9}});
  const std::vector<BoundCheck> failed = CheckBounds(metrics, {{"ate_rmse_m", 0.098}, {"map_f1", 0.9}});
  const std::vector<dpeval::FilterLevel> flat(1);
  const dpeval::TrackHealth quiet;  // no episode, no truth

  Verdict v = MakeVerdict(met, &quiet, flat);
  EXPECT_EQ(v.status, VerdictStatus::kPass);
  EXPECT_EQ(VerdictLine(v), "PASS: all 1 bounds met; track held: no collapse of the scan match");
  v = MakeVerdict(failed, &quiet, flat);
  EXPECT_EQ(v.status, VerdictStatus::kFail);
  EXPECT_EQ(v.headline, "FAIL: 1 of 2 bounds missed; track held");
  EXPECT_EQ(v.bounds, "bounds: 1 of 2 missed: ate_rmse_m = 0.56 (<= 0.098)");
  v = MakeVerdict({}, nullptr, {});
  EXPECT_EQ(v.headline, "No bounds set");
  EXPECT_EQ(v.track, "track health not assessed (no filter statistics)");

  const dpeval::TrackHealth lost = Health(true, true);
  v = MakeVerdict(met, &lost, flat);  // a loss whatever the bounds say
  EXPECT_EQ(v.status, VerdictStatus::kLost);
  EXPECT_EQ(v.headline, "LOST TRACK at 60.2 s; all 1 bounds met");
  EXPECT_EQ(v.track,
            "lost track at 60.2 s (scan 301): position error 0.04 m -> 0.30 m by 70.0 s; the "
            "filter saw: best log weight -386 against a median of -38, distinct particles 25 -> "
            "1, 1 of 300 proposals surviving culling, for 25 iterations (60.2 s to 65.0 s)");
  EXPECT_EQ(VerdictLine(v).substr(0, 75),
            "LOST TRACK at 60.2 s (scan 301): position error 0.04 m -> 0.30 m by 70.0 s;");
  EXPECT_EQ(VerdictLine(v).substr(VerdictLine(v).size() - 18), "; all 1 bounds met");
  const dpeval::TrackHealth lost_filter_only = Health(true, false);
  EXPECT_NE(TrackHealthLine(lost_filter_only, flat)
                .find("lost track at 60.2 s (scan 301) (from the filter's statistics); the filter "
                      "saw: best log weight -386"),
            std::string::npos);
  const dpeval::TrackHealth survived = Health(false, true);
  EXPECT_EQ(TrackHealthLine(survived, flat).substr(0, 60),
            "track held: 1 collapse of the scan match survived (60.2 s; w");
  EXPECT_NE(TrackHealthLine(survived, flat).find("; the position error never jumped"),
            std::string::npos);
  // Two levels: the episode names its level.
  std::vector<dpeval::FilterLevel> two(2);
  two[0].name = "low";
  two[1].name = "high";
  dpeval::TrackHealth high = Health(true, false);
  high.episodes[0].level = 1;
  EXPECT_NE(TrackHealthLine(high, two).find("the filter saw: high level: best log weight"),
            std::string::npos);
  // The report shows the lost verdict in red before everything else.
  ReportInputs inputs;
  inputs.metrics = metrics;
  inputs.health = lost;
  inputs.levels = flat;
  const std::string html = RenderReportHtml(inputs);
  EXPECT_NE(html.find("<div class=\"verdict lost\"><div class=\"headline\">LOST TRACK at 60.2 s; "
                      "no bounds set</div>"),
            std::string::npos);
}

constexpr const char* kIteration =
    R"({"iteration": 1, "scan": 4, "proposals": 300, "recovery_proposals": 0, "after_cheap": 60,
        "after_full": 30, "kept_distinct": 20, "ancestry_nodes": 50, "grid_entries": 9000,
        "cache_rows": 700, "best_log_weight": -35.5, "ms": 12.5})";

TEST(RunJsonTest, ReadsTheFlatAndTheLevelsLayouts) {
  const std::string flat = std::string(R"({"mode": "flat", "config": {"filter": {"particles": 30,
      "samples_resolved": 300}}, "iterations": [)") + kIteration + "]}";
  FilterRun run = ParseRunJson(flat, "run.json");
  ASSERT_EQ(run.levels.size(), 1u);
  EXPECT_EQ(run.mode, "flat");
  EXPECT_EQ(run.levels[0].name, "flat");
  EXPECT_EQ(run.levels[0].particles, 30u);
  EXPECT_EQ(run.levels[0].samples, 300u);
  ASSERT_EQ(run.levels[0].iterations.size(), 1u);
  const dpeval::FilterIteration& it = run.levels[0].iterations[0];
  EXPECT_EQ(it.scan, 4u);
  EXPECT_EQ(it.first_scan, 4u);
  EXPECT_EQ(it.after_full, 30u);
  EXPECT_EQ(it.grid_entries, 9000u);
  EXPECT_DOUBLE_EQ(it.best_log_weight, -35.5);
  EXPECT_DOUBLE_EQ(it.ms, 12.5);
  Trajectory trajectory;
  for (int i = 0; i < 6; ++i) trajectory.push_back({100.0 + 0.2 * i, Pose2{}});
  StampIterations(run, trajectory);
  EXPECT_DOUBLE_EQ(run.levels[0].iterations[0].time_s, 100.8);

  std::string high_iteration = kIteration;
  high_iteration.replace(high_iteration.find("\"scan\": 4"), 9, "\"first_scan\": 2, \"last_scan\": 5");
  const std::string levels = std::string(R"({"mode": "hierarchical", "levels": [
      {"level": 0, "name": "low", "particles": 30, "samples": 300, "iterations": [)") +
                             kIteration + R"(]},
      {"level": 1, "name": "high", "particles": 10, "samples": 100, "iterations": [)" +
                             high_iteration + "]}]}";
  run = ParseRunJson(levels, "run.json");
  EXPECT_EQ(run.mode, "hierarchical");
  ASSERT_EQ(run.levels.size(), 2u);
  EXPECT_EQ(run.levels[0].name, "low");
  EXPECT_EQ(run.levels[1].name, "high");
  EXPECT_EQ(run.levels[1].particles, 10u);
  EXPECT_EQ(run.levels[1].iterations[0].first_scan, 2u);
  EXPECT_EQ(run.levels[1].iterations[0].scan, 5u);
  StampIterations(run, trajectory);
  EXPECT_DOUBLE_EQ(run.levels[1].iterations[0].time_s, 101.0);

  // Errors name the file and the field.
  std::string broken = levels;
  broken.replace(broken.find("\"best_log_weight\": -35.5", broken.find("\"high\"")), 24,
                 "\"best_log_weight\": \"x\"");
  try {
    ParseRunJson(broken, "out/run.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "out/run.json");
    EXPECT_EQ(e.field(), "levels[1].iterations[0].best_log_weight");
  }
  EXPECT_THROW(ParseRunJson("{\"iterations\": []}", "run.json"), InputError);  // no config
  EXPECT_THROW(ParseRunJson("not json", "run.json"), InputError);
}

TEST(RunJsonTest, ReadsTheMotionModelAndSummarisesHowItMoved) {
  const std::string head = std::string(R"({"mode": "flat", "config": {"filter": {"particles": 30,
      "samples_resolved": 300}}, "iterations": [)") + kIteration + "], ";
  const std::string learned = head + R"("motion": {"source": "unbiased", "learn": true,
      "start": {"mean_d_d": 1.0, "mean_t_t": 1.0, "sigma_t_t": 0.1405},
      "final": {"mean_d_d": 0.95, "mean_t_t": 1.03, "sigma_t_t": 0.05},
      "updates": [{"step": 20, "pairs": 20, "model": {"mean_d_d": 0.97}},
                  {"step": 40, "pairs": 40, "model": {"mean_d_d": 0.95}}]}})";
  const FilterRun run = ParseRunJson(learned, "run.json");
  ASSERT_TRUE(run.motion.has_value());
  EXPECT_EQ(run.motion->source, "unbiased");
  EXPECT_TRUE(run.motion->learn);
  ASSERT_EQ(run.motion->updates.size(), 2u);
  EXPECT_EQ(run.motion->updates[1].step, 40u);
  EXPECT_DOUBLE_EQ(run.motion->updates[0].model.at("mean_d_d"), 0.97);
  EXPECT_EQ(MotionModelSummary(*run.motion),
            "unbiased, learned: 2 updates (the last at processed scan 40), travel mean 1.0000 -> "
            "0.9500, turn mean 1.0000 -> 1.0300, turn sigma per rad 0.1405 -> 0.0500");

  // Two passes: the first pass's online updates, then the refit the second pass used.
  const std::string two_passes = head + R"("motion": {"source": "unbiased", "learn": true,
      "passes": 2, "start": {"mean_d_d": 1.0, "mean_t_t": 1.0, "sigma_t_t": 0.1405},
      "final": {"mean_d_d": 0.98, "mean_t_t": 1.01, "sigma_t_t": 0.02},
      "updates": [{"step": 20, "pairs": 20, "kind": "online", "model": {"mean_d_d": 0.97}},
                  {"step": 45, "pairs": 44, "kind": "refit", "model": {"mean_d_d": 0.98}}]}})";
  const FilterRun refitted = ParseRunJson(two_passes, "run.json");
  EXPECT_EQ(refitted.motion->passes, 2u);
  EXPECT_FALSE(refitted.motion->updates[0].refit);
  EXPECT_TRUE(refitted.motion->updates[1].refit);
  EXPECT_EQ(run.motion->passes, 1u);  // run.json before the passes
  EXPECT_EQ(MotionModelSummary(*refitted.motion),
            "unbiased, learned: 1 update (the last at processed scan 20), then refitted to the "
            "whole path and mapped again (2 passes), travel mean 1.0000 -> 0.9800, turn mean "
            "1.0000 -> 1.0100, turn sigma per rad 0.1405 -> 0.0200");
  try {
    ParseRunJson(head + R"("motion": {"source": "unbiased", "learn": true, "start": {},
        "final": {}, "updates": [{"step": 20, "pairs": 20, "kind": "later", "model": {}}]}})",
                 "run.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "motion.updates[0].kind");
  }

  // A given model, a learner that has not updated yet, and no motion entry at all.
  const std::string given = head + R"("motion": {"source": "given", "learn": false,
      "start": {}, "final": {}, "updates": []}})";
  EXPECT_EQ(MotionModelSummary(*ParseRunJson(given, "run.json").motion), "given, not learned");
  const std::string waiting = head + R"("motion": {"source": "unbiased", "learn": true,
      "start": {}, "final": {}, "updates": []}})";
  EXPECT_EQ(MotionModelSummary(*ParseRunJson(waiting, "run.json").motion),
            "unbiased, learning (no update yet)");
  EXPECT_FALSE(ParseRunJson(head + R"("motion": null})", "run.json").motion.has_value());

  // A bad motion entry names its field.
  try {
    ParseRunJson(head + R"("motion": {"source": "unbiased", "learn": true, "start": {},
        "final": {}, "updates": [{"step": 20, "pairs": 20, "model": {"mean_d_d": "x"}}]}})",
                 "run.json");
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "motion.updates[0].model.mean_d_d");
  }
}

}  // namespace
}  // namespace dpslam::report
