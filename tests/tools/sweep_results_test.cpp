// Aggregation of a sweep (issue 14) over run folders with known metrics: results.csv rows,
// summary.csv statistics and bounds, and the paired comparison on summary.html.

#include "cli/sweep_results.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// Scenario s, variants A and B, seeds 1..5: A's ATE 0.1 .. 0.5 with map F1 0.9; B's ATE 0.05,
// 0.10, 0.15, 0.20 with F1 0.95 and its seed 5 crashed. Bounds: ATE <= 0.25, F1 >= 0.92.
class SweepResultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dpslam_results_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    plan_.name = "known";
    plan_.version = "test";
    plan_.scenarios = {"s"};
    plan_.variants = {"A", "B"};
    plan_.comparisons = {{"A", "B"}};
    const double ate_a[] = {0.1, 0.2, 0.3, 0.4, 0.5};
    const double ate_b[] = {0.05, 0.1, 0.15, 0.2};
    for (const std::string variant : {"A", "B"}) {
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        PlannedRun run;
        run.index = plan_.runs.size();
        run.scenario = "s";
        run.variant = variant;
        run.seed = seed;
        run.filter_seed = seed;
        run.dir = "runs/s/" + variant + "/seed-" + std::to_string(seed);
        run.input_hash = "hash" + std::to_string(run.index);
        run.expect = {{"ate_rmse_m", 0.25}, {"map_f1", 0.92}};
        const fs::path run_dir = dir_ / run.dir;
        fs::create_directories(run_dir);
        RunOutcome outcome;
        outcome.input_hash = run.input_hash;
        outcome.wall_s = 2.0;
        outcome.cpu_s = 1.5;
        outcome.peak_memory_kb = 2048;
        if (variant == "B" && seed == 5) {
          outcome.exit_code = -1;
          outcome.signal = 9;
          outcome.status = "crashed";
          outcome.stderr_tail = "killed <here>";
        } else {
          const double ate = variant == "A" ? ate_a[seed - 1] : ate_b[seed - 1];
          std::ofstream(run_dir / "metrics.json")
              << "{\"ate_rmse_m\": " << ate
              << ", \"ate_count\": 41, \"map_f1\": " << (variant == "A" ? "0.9" : "0.95")
              << ", \"loop_closure_error_max_m\": null}\n";
          std::ofstream(run_dir / "run.json") << "{\"wall_s\": 1.25, \"cpu_s\": 1.0}\n";
          outcome.exit_code = variant == "A" || ate > 0.25 ? 3 : 0;
          outcome.status = outcome.exit_code == 3 ? "bounds_failed" : "ok";
        }
        WriteOutcome(run_dir, outcome);
        plan_.runs.push_back(run);
      }
    }
    records_ = CollectRuns(plan_, dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  SweepPlan plan_;
  std::vector<RunRecord> records_;
};

TEST_F(SweepResultsTest, OneRowPerRunWithEveryMetric) {
  const std::string csv = ResultsCsv(records_);
  std::stringstream lines(csv);
  std::string header, first, crashed;
  std::getline(lines, header);
  EXPECT_EQ(header,
            "index,scenario,variant,seed,filter_seed,status,exit_code,ate_rmse_m,ate_count,map_f1,"
            "loop_closure_error_max_m,bounds_met,wall_s,cpu_s,peak_memory_mb,map_wall_s,map_cpu_s");
  std::getline(lines, first);
  EXPECT_EQ(first, "0,s,A,1,1,bounds_failed,3,0.1,41,0.9,,0,2,1.5,2,1.25,1");
  for (int i = 0; i < 9; ++i) std::getline(lines, crashed);
  EXPECT_EQ(crashed, "9,s,B,5,5,crashed,-1,,,,,,2,1.5,2,,");
  EXPECT_EQ(records_.size(), 10u);
  EXPECT_FALSE(records_[9].done);
  EXPECT_TRUE(records_[5].done);
  EXPECT_TRUE(records_[5].bounds_met.value());
  EXPECT_FALSE(records_[0].bounds_met.value());  // F1 0.9 < 0.92
}

TEST_F(SweepResultsTest, SummaryStatisticsAndBounds) {
  std::map<std::string, std::vector<std::string>> rows;  // "variant/metric" -> cells
  std::stringstream lines(SummaryCsv(plan_, records_));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line,
            "scenario,variant,metric,runs,count,mean,sd,min,median,max,bound,bound_kind,"
            "within_bound");
  while (std::getline(lines, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), 13u) << line;
    rows[cells[1] + "/" + cells[2]] = cells;
  }
  const std::vector<std::string>& a = rows.at("A/ate_rmse_m");
  EXPECT_EQ(a[3], "5");
  EXPECT_EQ(a[4], "5");
  EXPECT_NEAR(std::stod(a[5]), 0.3, 1e-12);
  EXPECT_NEAR(std::stod(a[6]), std::sqrt(0.025), 1e-12);
  EXPECT_EQ(a[7], "0.1");
  EXPECT_NEAR(std::stod(a[8]), 0.3, 1e-12);
  EXPECT_EQ(a[9], "0.5");
  EXPECT_EQ(a[10], "0.25");
  EXPECT_EQ(a[11], "<=");
  EXPECT_EQ(a[12], "2");
  const std::vector<std::string>& b = rows.at("B/ate_rmse_m");
  EXPECT_EQ(b[3], "5");  // planned
  EXPECT_EQ(b[4], "4");  // with a value: the crashed run has none
  EXPECT_NEAR(std::stod(b[5]), 0.125, 1e-12);
  EXPECT_NEAR(std::stod(b[6]), std::sqrt(0.0125 / 3.0), 1e-12);
  EXPECT_EQ(b[12], "4");
  EXPECT_EQ(rows.at("B/map_f1")[11], ">=");
  EXPECT_EQ(rows.at("B/map_f1")[12], "4");
  EXPECT_EQ(rows.at("A/map_f1")[12], "0");
  EXPECT_EQ(rows.at("A/bounds_met")[5], "0");
  EXPECT_EQ(rows.at("B/bounds_met")[5], "1");
  EXPECT_EQ(rows.at("A/loop_closure_error_max_m")[4], "0");
  EXPECT_EQ(rows.at("A/loop_closure_error_max_m")[5], "");
}

TEST_F(SweepResultsTest, PagePairsTheSeedsAndListsTheFailure) {
  WriteAggregates(plan_, dir_, records_);
  const std::string html = ReadText(dir_ / "summary.html");
  EXPECT_NE(html.find("B against A (paired over the same seeds)"), std::string::npos);
  // ATE over seeds 1..4: B better on all 4; exact sign and Wilcoxon p = 2 / 2^4 = 0.125.
  const std::string ate_row = html.substr(html.find("<tr><td>ate_rmse_m</td><td>lower</td>"));
  EXPECT_EQ(ate_row.rfind("<tr><td>ate_rmse_m</td><td>lower</td><td class=\"num\">4</td>", 0), 0u)
      << ate_row.substr(0, 300);
  EXPECT_NE(ate_row.find("4/4 (100 %)"), std::string::npos);
  EXPECT_NE(ate_row.find("<td class=\"num\">0.125</td><td class=\"num\">0.125</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr><td>map_f1</td><td>higher</td>"), std::string::npos);
  EXPECT_NE(html.find("runs/s/B/seed-5: crashed (exit code -1)"), std::string::npos);
  EXPECT_NE(html.find("killed &lt;here&gt;"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir_ / "results.csv"));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "summary.csv"));
}

}  // namespace
}  // namespace dpslam::cli
