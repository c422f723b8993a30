// The pieces behind the command line: the progress line's text, the count validators and the
// output folders' marker and stale-output rules (tools/cli/progress.hpp, command_line.hpp,
// output_folder.hpp).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "cli/command_line.hpp"
#include "cli/output_folder.hpp"
#include "cli/progress.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/atomic_file.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

TEST(ProgressText, CountPercentageElapsedRateAndEta) {
  EXPECT_EQ(FormatProgress("map", "scans", 120, 480, 12.0),
            "map: 120/480 scans (25.0 %), 0:12 elapsed, 10.0 scans/s, ETA 0:36");
  EXPECT_EQ(FormatProgress("map", "scans", 480, 480, 61.5),
            "map: 480/480 scans (100.0 %), 1:01 elapsed, 7.8 scans/s, ETA 0:00");
}

TEST(ProgressText, WithoutATotalOrBeforeAnything) {
  EXPECT_EQ(FormatProgress("info", "scans", 300, 0, 2.0),
            "info: 300 scans, 0:02 elapsed, 150.0 scans/s");
  EXPECT_EQ(FormatProgress("map", "scans", 0, 551, 0.0), "map: 0/551 scans (0.0 %), 0:00 elapsed");
  // More done than the total (a short count) stays at 100 % with no negative ETA.
  EXPECT_EQ(FormatProgress("map", "scans", 12, 10, 1.0),
            "map: 12/10 scans (100.0 %), 0:01 elapsed, 12.0 scans/s, ETA 0:00");
}

TEST(ProgressText, Durations) {
  EXPECT_EQ(FormatDuration(0.0), "0:00");
  EXPECT_EQ(FormatDuration(59.99), "0:59");
  EXPECT_EQ(FormatDuration(3599.0), "59:59");
  EXPECT_EQ(FormatDuration(3600.0), "1:00:00");
  EXPECT_EQ(FormatDuration(90061.0), "25:01:01");
  EXPECT_EQ(FormatDuration(-5.0), "0:00");
}

// What a validator says about `text` ("" when it passes).
std::string Check(const CLI::Validator& validator, std::string text) { return validator(text); }

TEST(CountValidator, AcceptsWholeNumbersInRangeOnly) {
  const CLI::Validator count = CountIn(1, 1000);
  EXPECT_EQ(Check(count, "1"), "");
  EXPECT_EQ(Check(count, "1000"), "");
  EXPECT_EQ(Check(count, "0"), "0 is too small (at least 1)");
  EXPECT_EQ(Check(count, "1001"), "1001 is too large (at most 1000)");
  EXPECT_EQ(Check(count, "-5"), "'-5' is negative");
  EXPECT_EQ(Check(count, "1e3"), "'1e3' is not a whole number");
  EXPECT_EQ(Check(count, "0x10"), "'0x10' is not a whole number");
  EXPECT_EQ(Check(count, "2.5"), "'2.5' is not a whole number");
  EXPECT_EQ(Check(count, ""), "'' is not a whole number");
  EXPECT_EQ(Check(count, "+3"), "'+3' is not a whole number");
  EXPECT_EQ(Check(CountIn(0, UINT64_MAX), "18446744073709551616"),
            "18446744073709551616 is too large (at most 18446744073709551615)");
}

TEST(NumberValidator, FiniteAndAboveTheBound) {
  EXPECT_EQ(Check(NumberAbove(0.0, false), "0.5"), "");
  EXPECT_EQ(Check(NumberAbove(0.0, false), "0"), "0 must be greater than 0");
  EXPECT_EQ(Check(NumberAbove(0.0, true), "0"), "");
  EXPECT_EQ(Check(NumberAbove(0.0, true), "-1e-9"), "-1e-9 must be at least 0");
  EXPECT_EQ(Check(NumberAbove(0.0, true), "nan"), "'nan' is not a finite number");
  EXPECT_EQ(Check(NumberAbove(0.0, true), "inf"), "'inf' is not a finite number");
  EXPECT_EQ(Check(NumberAbove(0.0, true), "1e999"), "'1e999' is not a finite number");
  EXPECT_EQ(Check(NumberAbove(0.0, true), "2m"), "'2m' is not a number");
}

TEST(OutputStages, EveryNameDpslamWrites) {
  EXPECT_EQ(StageOfOutput("log.clf"), OutputStage::kSimulation);
  EXPECT_EQ(StageOfOutput("scenario.yaml"), OutputStage::kSimulation);
  EXPECT_EQ(StageOfOutput("map.png"), OutputStage::kMap);
  EXPECT_EQ(StageOfOutput("run.json"), OutputStage::kMap);
  EXPECT_EQ(StageOfOutput("report.html"), OutputStage::kEvaluation);
  EXPECT_EQ(StageOfOutput("errors.png"), OutputStage::kEvaluation);
  EXPECT_EQ(StageOfOutput("animation.gif"), OutputStage::kEvaluation);
  EXPECT_EQ(StageOfOutput("notes.txt"), std::nullopt);
  EXPECT_EQ(StageOfOutput(kIncompleteMarker), std::nullopt);
}

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Touch(const std::string& name) { WriteFileAtomically(dir_ / name, "old"); }
  bool Has(const std::string& name) const { return fs::exists(dir_ / name); }
  fs::path dir_ =
      fs::temp_directory_path() / ("dpslam_output_folder_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(OutputFolderTest, MapRemovesTheOldEvaluationAndKeepsItsInputs) {
  for (const char* name : {"log.clf", "truth.tum", "map.pgm", "trajectory.tum", "metrics.json",
                           "report.html", "errors.png", "notes.txt"}) {
    Touch(name);
  }
  OutputFolder folder(dir_, "map", OutputStage::kMap, OutputStage::kMap);
  EXPECT_FALSE(Has("metrics.json"));
  EXPECT_FALSE(Has("report.html"));
  EXPECT_FALSE(Has("errors.png"));
  for (const char* kept : {"log.clf", "truth.tum", "map.pgm", "trajectory.tum", "notes.txt"}) {
    EXPECT_TRUE(Has(kept)) << kept;
  }
}

TEST_F(OutputFolderTest, SimulateRemovesEverythingDerivedFromTheOldLog) {
  for (const char* name : {"log.clf", "map.yaml", "map.png", "run.json", "metrics.json"}) {
    Touch(name);
  }
  OutputFolder folder(dir_, "simulate", OutputStage::kSimulation, OutputStage::kSimulation);
  EXPECT_TRUE(Has("log.clf"));
  for (const char* gone : {"map.yaml", "map.png", "run.json", "metrics.json"}) {
    EXPECT_FALSE(Has(gone)) << gone;
  }
}

TEST_F(OutputFolderTest, TheMarkerLivesUntilTheLastStageIsDone) {
  Touch("trajectory.tum");
  OutputFolder folder(dir_, "run", OutputStage::kSimulation, OutputStage::kEvaluation);
  EXPECT_TRUE(Has(kIncompleteMarker));
  EXPECT_THROW(RequireComplete(dir_ / "log.clf"), InputError);
  folder.Done(OutputStage::kSimulation);
  EXPECT_NO_THROW(RequireComplete(dir_ / "log.clf"));  // its stage is complete
  EXPECT_THROW(RequireComplete(dir_ / "trajectory.tum"), InputError);
  EXPECT_THROW(RequireComplete(dir_ / "notes.txt"), InputError);  // unknown: not trusted
  folder.Done(OutputStage::kMap);
  EXPECT_NO_THROW(RequireComplete(dir_ / "trajectory.tum"));
  EXPECT_TRUE(Has(kIncompleteMarker));
  folder.Done(OutputStage::kEvaluation);
  EXPECT_FALSE(Has(kIncompleteMarker));
  EXPECT_NO_THROW(RequireComplete(dir_ / "notes.txt"));
}

TEST_F(OutputFolderTest, TheRefusalNamesTheInputAndTheMarker) {
  { OutputFolder stopped(dir_, "map", OutputStage::kMap, OutputStage::kMap); }
  try {
    RequireComplete(dir_ / "trajectory.tum");
    FAIL() << "an input of an incomplete folder was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((dir_ / "trajectory.tum").string() + ": its folder is incomplete"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find((dir_ / kIncompleteMarker).string()), std::string::npos) << what;
    EXPECT_NE(what.find("dpslam map (pid "), std::string::npos) << what;
  }
}

TEST_F(OutputFolderTest, AFileIsNoFolder) {
  Touch("file");
  EXPECT_THROW(OutputFolder(dir_ / "file", "map", OutputStage::kMap, OutputStage::kMap),
               OutputError);
  try {
    OutputFolder folder(dir_ / "file" / "sub", "map", OutputStage::kMap, OutputStage::kMap);
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write " + (dir_ / "file" / "sub").string() + ": Not a directory");
  }
}

}  // namespace
}  // namespace dpslam::cli
