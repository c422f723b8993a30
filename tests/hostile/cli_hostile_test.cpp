// The hostile suite's command-line part (issue 13): flags and output paths a hostile or careless
// user gives, each with the exit code and a fragment of the message it must produce. Bad counts
// (negative, zero, fractional, huge, non-numeric), bad numbers, unknown verbs and options,
// renamed options, missing values and files, directories given as files and files as folders,
// unwritable outputs, full devices, inputs of an incomplete folder. Exit 2 is a usage error
// (nothing read, nothing written), exit 1 bad input or an output that cannot be written.
//
// Placeholders in a case's arguments: {LOG} the loop5 log, {EVAL} tests/data/eval/, {T} a
// scratch folder with {T}/file (a regular file), {T}/dir (a folder), {T}/sim (a simulated
// tiny_room, made only for the cases that use it), {T}/incomplete (a folder marked incomplete,
// holding log.clf and trajectory.tum).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "dpslam/io/atomic_file.hpp"
#include "testing/run_dpslam.hpp"

namespace {

namespace fs = std::filesystem;
using dpslam::testing::CommandResult;
using dpslam::testing::RunDpslam;

struct HostileCase {
  const char* name;
  std::string arguments;
  int exit_code;
  std::string fragment;  // must appear in stderr (or stdout for exit 0)
};

// gtest (and ctest's test list) show a case by its command line.
void PrintTo(const HostileCase& c, std::ostream* os) { *os << "dpslam " << c.arguments; }

// Short forms for the cases.
const std::string kMap = "map {LOG} -o {T}/out_map ";
const std::string kEval = "eval --estimate {EVAL}estimate.tum --truth {EVAL}truth.tum ";
const std::string kFit = "fit-motion {T}/sim/log.clf --truth {T}/sim/truth.tum ";
const std::string kSimulate = "simulate scenarios/tiny_room.yaml ";
const std::string kRun = "run scenarios/tiny_room.yaml ";

const std::vector<HostileCase>& Cases() {
  static const std::vector<HostileCase> cases = {
      // Counts of the filter.
      {"ParticlesNegative", kMap + "--particles -5", 2, "--particles: '-5' is negative"},
      {"ParticlesZero", kMap + "--particles 0", 2, "--particles: 0 is too small (at least 1)"},
      {"ParticlesWord", kMap + "--particles many", 2, "--particles: 'many' is not a whole number"},
      {"ParticlesExponent", kMap + "--particles 1e3", 2, "'1e3' is not a whole number"},
      {"ParticlesFraction", kMap + "--particles 2.5", 2, "'2.5' is not a whole number"},
      {"ParticlesHex", kMap + "--particles 0x10", 2, "'0x10' is not a whole number"},
      {"ParticlesPlusSign", kMap + "--particles +7", 2, "'+7' is not a whole number"},
      {"ParticlesEmpty", kMap + "--particles ''", 2, "--particles: '' is not a whole number"},
      {"ParticlesHuge", kMap + "--particles 99999999999999999999", 2,
       "99999999999999999999 is too large"},
      {"ParticlesOverTheFilterLimit", kMap + "--particles 2000000", 2,
       "--particles 2000000: filter.particles: 2000000 is outside the allowed range [1, 100000]"},
      {"ParticlesMissingValue", kMap + "--particles", 2, "--particles"},
      {"ParticlesTwice", kMap + "--particles 5 --particles 6", 2, "--particles"},
      {"SamplesNegative", kMap + "--samples -1", 2, "--samples: '-1' is negative"},
      {"SamplesWord", kMap + "--samples all", 2, "--samples: 'all' is not a whole number"},
      {"SamplesBelowParticles", kMap + "--particles 30 --samples 5", 2,
       "--samples 5: filter.samples: 5 is outside the allowed range [30, 1000000]"},
      {"ThreadsNegative", kMap + "--threads -1", 2, "--threads: '-1' is negative"},
      {"ThreadsHuge", kMap + "--threads 5000", 2, "--threads: 5000 is too large (at most 1024)"},
      {"ThreadsFraction", kMap + "--threads 1.5", 2, "--threads: '1.5' is not a whole number"},
      {"MaxScansZero", kMap + "--max-scans 0", 2, "--max-scans: 0 is too small (at least 1)"},
      {"MaxScansNegative", kMap + "--max-scans -3", 2, "--max-scans: '-3' is negative"},
      {"MaxScansExponent", kMap + "--max-scans 1e9", 2, "--max-scans: '1e9' is not a whole number"},
      // Seeds.
      {"FilterSeedNegative", kMap + "--filter-seed -1", 2, "--filter-seed: '-1' is negative"},
      {"FilterSeedOverflow", kMap + "--filter-seed 18446744073709551616", 2,
       "--filter-seed: 18446744073709551616 is too large"},
      {"FilterSeedWord", kMap + "--filter-seed random", 2, "'random' is not a whole number"},
      {"FilterSeedLargestIsFine",
       kMap + "--filter-seed 18446744073709551615 --max-scans 3 --particles 2 -q", 0, ""},
      {"SimSeedNegative", kRun + "-o {T}/out_run --sim-seed -1", 2, "--sim-seed: '-1' is negative"},
      {"SimSeedFraction", kSimulate + "-o {T}/out_sim --sim-seed 1.5", 2,
       "--sim-seed: '1.5' is not a whole number"},
      {"SimSeedHuge", kSimulate + "-o {T}/out_sim --sim-seed 99999999999999999999999", 2,
       "too large"},
      {"RunFilterSeedNegative", kRun + "-o {T}/out_run --filter-seed -2", 2,
       "--filter-seed: '-2' is negative"},
      {"RunParticlesNegative", kRun + "-o {T}/out_run --particles -5", 2,
       "--particles: '-5' is negative"},
      {"RunSamplesBelowParticles", kRun + "-o {T}/out_run --particles 10 --samples 3", 2,
       "--samples 3: filter.samples: 3 is outside the allowed range [10, 1000000]"},
      // Renamed options.
      {"OldSeedInMap", kMap + "--seed 3", 2,
       "--seed was renamed: use --sim-seed (the simulation) or --filter-seed (the filter)"},
      {"OldSeedInSimulate", kSimulate + "-o {T}/out_sim --seed 3", 2, "--seed was renamed"},
      {"OldSlamSeedInRun", kRun + "-o {T}/out_run --slam-seed 3", 2,
       "--slam-seed was renamed: use --filter-seed"},
      {"OldOutInSimulate", kSimulate + "--out {T}/out_sim", 2,
       "--out was renamed: use -o/--output"},
      // Verbs.
      {"UnknownVerbNearMiss", "mpa {LOG}", 2, "dpslam: unknown verb 'mpa' (did you mean 'map'?)"},
      {"UnknownVerbFar", "frobnicate", 2,
       "dpslam: unknown verb 'frobnicate'\nverbs: info, simulate"},
      {"UnknownVerbCase", "MAP {LOG} -o {T}/out_map", 2,
       "unknown verb 'MAP' (did you mean 'map'?)"},
      {"UnknownVerbTypo", "evl --estimate x", 2, "unknown verb 'evl' (did you mean 'eval'?)"},
      {"NoVerb", "", 2, "dpslam: no verb given\nverbs: info"},
      {"OnlyAnOption", "--bogus", 2, "dpslam: unknown option '--bogus' before the verb"},
      {"OptionBeforeTheVerb", "-q map {LOG} -o {T}/out_map", 2, "unknown option '-q' before"},
      {"EmptyVerb", "''", 2, "dpslam: unknown verb ''"},
      // Options and positionals.
      {"UnknownOption", kMap + "--bogus", 2,
       "dpslam map: The following argument was not expected: --bogus"},
      {"UnknownShortOption", kMap + "-x", 2, "-x"},
      {"MissingLog", "map -o {T}/out_map", 2, "dpslam map: log is required"},
      {"MissingOutput", "map {LOG}", 2, "dpslam map: --output is required"},
      {"OutputWithoutValue", "map {LOG} -o", 2, "--output"},
      {"TwoLogs", "map {LOG} {LOG} -o {T}/out_map", 2, "not expected"},
      {"EmptyOutputFolder", "map {LOG} -o ''", 2, "--output: the path is empty"},
      {"EmptyOutputFile", "info {LOG} -o ''", 2, "--output: the path is empty"},
      {"SimulateMissingScenario", "simulate -o {T}/out_sim", 2, "scenario is required"},
      {"RunMissingOutput", kRun, 2, "dpslam run: --output is required"},
      {"InfoMissingLog", "info", 2, "LOG is required"},
      {"InfoBadFormat", "info {LOG} --format xml", 2, "--format: xml not in {auto,carmen,native}"},
      {"EvalNothing", "eval", 2, "--estimate is required"},
      {"EvalNoReference", "eval --estimate {EVAL}estimate.tum", 2, "dpslam eval: "},
      {"EvalEventsWithoutReport", kEval + "--events {EVAL}events.csv", 2,
       "--events needs --report"},
      {"EvalLoopRadiusZero", kEval + "--loop-radius 0", 2,
       "--loop-radius: 0 must be greater than 0"},
      {"EvalLoopRadiusNegative", kEval + "--loop-radius -1", 2, "-1 must be greater than 0"},
      {"EvalLoopRadiusNan", kEval + "--loop-radius nan", 2, "'nan' is not a finite number"},
      {"EvalLoopRadiusHuge", kEval + "--loop-radius 1e999", 2, "'1e999' is not a finite number"},
      {"EvalLoopRadiusWord", kEval + "--loop-radius far", 2, "'far' is not a number"},
      {"EvalMinTravelNegative", kEval + "--loop-min-travel -1", 2, "-1 must be at least 0"},
      // Without --truth fit-motion maps the log: the map verb's filter options are checked.
      {"FitWithoutTruthParticlesZero", "fit-motion {T}/sim/log.clf --particles 0", 2,
       "--particles: 0 is too small (at least 1)"},
      {"FitWithoutTruthSamplesBelowParticles",
       "fit-motion {T}/sim/log.clf --particles 10 --samples 5", 2,
       "filter.samples: 5 is outside the allowed range [10, 1000000]"},
      {"FitInflateZero", kFit + "--inflate 0", 2, "--inflate: 0 must be greater than 0"},
      {"FitInflateNegative", kFit + "--inflate -2", 2, "-2 must be greater than 0"},
      {"FitGateNan", kFit + "--gate-m nan", 2, "--gate-m: 'nan' is not a finite number"},
      {"FitGateNegative", kFit + "--gate-rad -0.1", 2, "--gate-rad: -0.1 must be at least 0"},
      {"FitCellsZero", kFit + "--cells-per-m 0", 2, "--cells-per-m: 0 must be greater than 0"},
      // Help and version.
      {"Version", "--version", 0, "dpslam "},
      {"MapHelp", "map --help", 0, "Example:\n  dpslam map "},
      {"RunShortHelp", "run -h", 0, "Exit codes: 0 ok"},
      // Missing input files.
      {"MapMissingLog", "map /nonexistent/log.clf -o {T}/out_map", 1, "/nonexistent/log.clf"},
      {"InfoMissingLogFile", "info /nonexistent/log.clf", 1, "/nonexistent/log.clf"},
      {"SimulateMissingScenarioFile", "simulate /nonexistent/s.yaml -o {T}/out_sim", 1,
       "/nonexistent/s.yaml"},
      {"RunMissingScenarioFile", "run /nonexistent/s.yaml -o {T}/out_run", 1,
       "/nonexistent/s.yaml"},
      {"EvalMissingEstimate", "eval --estimate /nonexistent/e.tum --truth {EVAL}truth.tum", 1,
       "/nonexistent/e.tum"},
      {"EvalMissingTruth", "eval --estimate {EVAL}estimate.tum --truth /nonexistent/t.tum", 1,
       "/nonexistent/t.tum"},
      {"FitMissingLog", "fit-motion /nonexistent/log.clf --truth {T}/sim/truth.tum", 1,
       "/nonexistent/log.clf"},
      {"MapMissingConfig", kMap + "--config /nonexistent/slam.yaml", 1, "/nonexistent/slam.yaml"},
      // Folders given as input files.
      {"InfoDirectory", "info {T}/dir", 1, "{T}/dir"},
      {"MapDirectoryAsLog", "map {T}/dir -o {T}/out_map", 1, "{T}/dir"},
      {"SimulateDirectoryAsScenario", "simulate {T}/dir -o {T}/out_sim", 1, "{T}/dir"},
      {"EvalDirectoryAsEstimate", "eval --estimate {T}/dir --truth {EVAL}truth.tum", 1, "{T}/dir"},
      // Outputs that cannot be written.
      {"InfoOutputIsADirectory", "info {LOG} -q -o {T}/dir", 1,
       "cannot write {T}/dir: is a directory"},
      {"EvalOutputIsADirectory", kEval + "-q -o {T}/dir", 1,
       "cannot write {T}/dir: is a directory"},
      {"InfoOutputInAMissingFolder", "info {LOG} -q -o /nonexistent/dir/info.txt", 1,
       "cannot write /nonexistent/dir/info.txt: No such file or directory"},
      {"EvalOutputInAMissingFolder", kEval + "-q -o /nonexistent/m.json", 1,
       "cannot write /nonexistent/m.json: No such file or directory"},
      {"InfoOutputFull", "info {LOG} -q -o /dev/full", 1,
       "cannot write /dev/full: No space left on device"},
      {"EvalOutputFull", kEval + "-q -o /dev/full", 1,
       "cannot write /dev/full: No space left on device"},
      {"FitOutputFull", kFit + "-q -o /dev/full", 1,
       "cannot write /dev/full: No space left on device"},
      {"InfoOutputToDevNull", "info {LOG} -q -o /dev/null", 0, ""},
      {"MapIntoAFile", "map {LOG} -q -o {T}/file", 1, "cannot write {T}/file: is not a directory"},
      {"SimulateIntoAFile", kSimulate + "-q -o {T}/file", 1,
       "cannot write {T}/file: is not a directory"},
      {"RunIntoADevice", kRun + "-q -o /dev/full", 1, "cannot write /dev/full: is not a directory"},
      {"MapBelowAFile", "map {LOG} -q -o {T}/file/sub", 1,
       "cannot write {T}/file/sub: Not a directory"},
      {"MapBelowADevice", "map {LOG} -q -o /dev/full/sub", 1,
       "cannot write /dev/full/sub: Not a directory"},
      {"ReportIntoAFile", kEval + "-q --report {T}/file", 1,
       "cannot write {T}/file: is not a directory"},
      // Inputs of a folder whose writer did not finish.
      {"EvalIncompleteEstimate",
       "eval --estimate {T}/incomplete/trajectory.tum --truth {EVAL}truth.tum", 1,
       "{T}/incomplete/trajectory.tum: its folder is incomplete"},
      {"MapIncompleteLog", "map {T}/incomplete/log.clf -o {T}/out_map", 1,
       "{T}/incomplete/log.clf: its folder is incomplete"},
      {"InfoIncompleteLog", "info {T}/incomplete/log.clf", 1, "its folder is incomplete"},
      {"FitIncompleteLog", "fit-motion {T}/incomplete/log.clf --truth {EVAL}truth.tum", 1,
       "its folder is incomplete"},
  };
  return cases;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

class CliHostileTest : public ::testing::TestWithParam<HostileCase> {
 protected:
  // The scratch folder of one case (cases run as separate processes under ctest).
  void SetUp() override {
    fs::remove_all(Scratch());
    fs::create_directories(Scratch() / "dir");
    dpslam::WriteFileAtomically(Scratch() / "file", "a file, not a folder\n");
    const fs::path incomplete = Scratch() / "incomplete";
    fs::create_directories(incomplete);
    fs::copy_file(std::string(DPSLAM_TEST_DATA_DIR) + "/eval/crisp.log", incomplete / "log.clf");
    fs::copy_file(std::string(DPSLAM_TEST_DATA_DIR) + "/eval/estimate.tum",
                  incomplete / "trajectory.tum");
    dpslam::WriteFileAtomically(incomplete / "dpslam-incomplete",
                                "dpslam run (pid 1) is writing this folder\n"
                                "writing: simulation map evaluation\n");
    if (GetParam().arguments.find("{T}/sim/") != std::string::npos) {
      const CommandResult sim = RunDpslam("simulate scenarios/tiny_room.yaml -q -o '" +
                                          (Scratch() / "sim").string() + "'");
      ASSERT_EQ(sim.exit_code, 0) << sim.err;
    }
  }
  void TearDown() override { fs::remove_all(Scratch()); }
  static fs::path Scratch() {
    return fs::temp_directory_path() / ("dpslam_cli_hostile_" + std::to_string(::getpid()));
  }
  static std::string Expand(const std::string& text) {
    std::string expanded = Replace(text, "{T}", Scratch().string());
    expanded = Replace(expanded, "{EVAL}", std::string(DPSLAM_TEST_DATA_DIR) + "/eval/");
    return Replace(expanded, "{LOG}", std::string(DPSLAM_SHARED_DATA_DIR) + "/dpslam/loop5.log");
  }
};

TEST_P(CliHostileTest, ExitCodeAndMessage) {
  const HostileCase& c = GetParam();
  const CommandResult r = RunDpslam(Expand(c.arguments));
  EXPECT_EQ(r.exit_code, c.exit_code) << "stderr: " << r.err << "\nstdout: " << r.out;
  const std::string& text = c.exit_code == 0 ? r.out + r.err : r.err;
  EXPECT_NE(text.find(Expand(c.fragment)), std::string::npos)
      << "expected \"" << Expand(c.fragment) << "\" in:\n"
      << text;
  EXPECT_EQ(r.err.find("terminate called"), std::string::npos) << r.err;
  if (c.exit_code == 2) {  // a usage error writes nothing
    for (const char* out : {"out_map", "out_sim", "out_run"}) {
      EXPECT_FALSE(fs::exists(Scratch() / out)) << out;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, CliHostileTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<HostileCase>& param) {
                           return std::string(param.param.name);
                         });

TEST(CliHostileSuite, HasAtLeast80Cases) { EXPECT_GE(Cases().size(), 80u); }

}  // namespace
