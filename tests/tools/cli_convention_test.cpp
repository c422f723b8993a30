// The command-line convention (tools/cli/command_line.hpp, README "The dpslam program") holds
// for every verb the program lists, including verbs added later: --help exits 0 and shows every
// default, an example and the exit codes; every verb takes -o/--output and -q/--quiet, and does
// write where -o says; usage errors exit 2 with a message that names what is wrong.

#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "testing/run_dpslam.hpp"

namespace {

namespace fs = std::filesystem;
using dpslam::testing::CommandResult;
using dpslam::testing::RunDpslam;

const std::string kLoop5 = std::string(DPSLAM_SHARED_DATA_DIR) + "/dpslam/loop5.log";
const std::string kEvalData = std::string(DPSLAM_TEST_DATA_DIR) + "/eval/";

// The verbs `dpslam --help` lists under "Subcommands:".
std::vector<std::string> ListedVerbs() {
  const CommandResult help = RunDpslam("--help");
  EXPECT_EQ(help.exit_code, 0) << help.err;
  std::vector<std::string> verbs;
  std::istringstream lines(help.out);
  bool in_list = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("Subcommands:", 0) == 0) {
      in_list = true;
      continue;
    }
    if (!in_list) continue;
    std::smatch match;
    if (!std::regex_match(line, match, std::regex(R"(  ([a-z][a-z-]*)\s.*)"))) break;
    verbs.push_back(match[1]);
  }
  return verbs;
}

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("dpslam_cli_convention_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(CliConventionTest, TheProgramListsTheKnownVerbs) {
  const std::vector<std::string> verbs = ListedVerbs();
  for (const char* verb : {"info", "simulate", "map", "eval", "run", "fit-motion"}) {
    EXPECT_NE(std::find(verbs.begin(), verbs.end(), verb), verbs.end()) << verb;
  }
}

TEST(CliConventionTest, EveryVerbsHelpShowsDefaultsAnExampleAndTheExitCodes) {
  const std::vector<std::string> verbs = ListedVerbs();
  ASSERT_FALSE(verbs.empty());
  // An option line: "  -o,--output DIR ..." or "  --particles P ..." (a flag has no type).
  const std::regex option_line(R"(  (-[a-zA-Z],)?--[a-z][a-z-]*( [A-Z][A-Za-z.]*)?(\s.*)?)");
  for (const std::string& verb : verbs) {
    SCOPED_TRACE(verb);
    const CommandResult help = RunDpslam(verb + " --help");
    EXPECT_EQ(help.exit_code, 0) << help.err;
    EXPECT_NE(help.out.find("Example:\n  dpslam " + verb + " "), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("Exit codes: 0 ok, 1 bad input"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("130 / 143 interrupted"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("-o,--output"), std::string::npos) << help.out;
    EXPECT_NE(help.out.find("-q,--quiet"), std::string::npos) << help.out;
    std::istringstream lines(help.out);
    std::size_t options_with_values = 0;
    for (std::string line; std::getline(lines, line);) {
      std::smatch match;
      if (!std::regex_match(line, match, option_line) || !match[2].matched) continue;
      ++options_with_values;
      const bool shows_default = line.find("(default: ") != std::string::npos;
      const bool required = line.find(" REQUIRED") != std::string::npos;
      EXPECT_TRUE(shows_default || required) << "no default shown: " << line;
    }
    EXPECT_GT(options_with_values, 0u) << help.out;
  }
}

TEST(CliConventionTest, NoVerbKeepsTheAmbiguousSeed) {
  for (const std::string& verb : ListedVerbs()) {
    const CommandResult help = RunDpslam(verb + " --help");
    EXPECT_EQ(help.out.find("--seed"), std::string::npos) << verb;
    EXPECT_EQ(help.out.find("--slam-seed"), std::string::npos) << verb;
  }
  EXPECT_NE(RunDpslam("simulate --help").out.find("--sim-seed"), std::string::npos);
  EXPECT_NE(RunDpslam("map --help").out.find("--filter-seed"), std::string::npos);
  const CommandResult run_help = RunDpslam("run --help");
  EXPECT_NE(run_help.out.find("--sim-seed"), std::string::npos);
  EXPECT_NE(run_help.out.find("--filter-seed"), std::string::npos);
  const CommandResult old = RunDpslam("map x -o y --seed 3");
  EXPECT_EQ(old.exit_code, 2);
  EXPECT_NE(old.err.find("--seed was renamed: use --sim-seed"), std::string::npos) << old.err;
}

TEST(CliConventionTest, InfoEvalAndFitMotionWriteTheirOutputFile) {
  const fs::path dir = TempDir("files");
  const CommandResult info =
      RunDpslam("info '" + kLoop5 + "' -q --json -o '" + (dir / "info.json").string() + "'");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_TRUE(info.out.empty()) << info.out;
  EXPECT_NE(dpslam::testing::ReadText(dir / "info.json").find("\"scans\": 551"), std::string::npos);

  const CommandResult eval =
      RunDpslam("eval -q --estimate " + kEvalData + "estimate.tum --truth " + kEvalData +
                "truth.tum -o '" + (dir / "metrics.json").string() + "'");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  EXPECT_TRUE(eval.out.empty()) << eval.out;
  EXPECT_NE(dpslam::testing::ReadText(dir / "metrics.json").find("\"ate_rmse_m\""),
            std::string::npos);

  const CommandResult simulate =
      RunDpslam("simulate scenarios/tiny_room.yaml -q -o '" + (dir / "sim").string() + "'");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  EXPECT_TRUE(simulate.out.empty()) << simulate.out;
  const CommandResult fit = RunDpslam("fit-motion '" + (dir / "sim/log.clf").string() +
                                      "' --truth '" + (dir / "sim/truth.tum").string() +
                                      "' -q -o '" + (dir / "motion.yaml").string() + "'");
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_TRUE(fit.out.empty()) << fit.out;
  EXPECT_NE(dpslam::testing::ReadText(dir / "motion.yaml").find("motion:\n  mean_c_d:"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(CliConventionTest, MapAndRunWriteTheirOutputFolder) {
  const fs::path dir = TempDir("folders");
  const CommandResult map = RunDpslam("map '" + kLoop5 + "' --max-scans 5 --particles 5 -q -o '" +
                                      (dir / "map").string() + "'");
  ASSERT_EQ(map.exit_code, 0) << map.err;
  EXPECT_TRUE(map.out.empty()) << map.out;
  EXPECT_TRUE(fs::exists(dir / "map/trajectory.tum"));
  EXPECT_TRUE(fs::exists(dir / "map/run.json"));

  // Too few scans to meet the scenario's bounds: exit 3, with every file written.
  const CommandResult run = RunDpslam(
      "run scenarios/tiny_room.yaml --max-scans 5 --particles 5 "
      "-q -o '" +
      (dir / "run").string() + "'");
  EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 3) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
  EXPECT_TRUE(fs::exists(dir / "run/metrics.json"));
  EXPECT_TRUE(fs::exists(dir / "run/report.html"));
  fs::remove_all(dir);
}

TEST(CliConventionTest, UsageErrorsExit2AndSayWhat) {
  const CommandResult verb = RunDpslam("mpa x");
  EXPECT_EQ(verb.exit_code, 2);
  EXPECT_NE(verb.err.find("dpslam: unknown verb 'mpa' (did you mean 'map'?)"), std::string::npos)
      << verb.err;
  EXPECT_NE(verb.err.find("info, simulate, map, eval, run, fit-motion"), std::string::npos)
      << verb.err;
  const CommandResult negative = RunDpslam("map '" + kLoop5 + "' -o /nonexistent --particles -5");
  EXPECT_EQ(negative.exit_code, 2);
  EXPECT_NE(negative.err.find("--particles: '-5' is negative"), std::string::npos) << negative.err;
  const CommandResult seed = RunDpslam(
      "run scenarios/tiny_room.yaml -o /nonexistent "
      "--sim-seed -1");
  EXPECT_EQ(seed.exit_code, 2);
  EXPECT_NE(seed.err.find("--sim-seed: '-1' is negative"), std::string::npos) << seed.err;
}

// Flat by default; --hierarchical or filter: {mode: hierarchical} turn the hierarchy on,
// --flat turns it off again where a scenario's block says hierarchical; the two flags exclude
// each other.
TEST(CliConventionTest, TheFilterModeFollowsTheDefaultTheBlockAndTheFlags) {
  const fs::path dir = TempDir("modes");
  const auto mode_of = [&dir](const std::string& command, const std::string& name) {
    const CommandResult result = RunDpslam(command + " -q -o '" + (dir / name).string() + "'");
    EXPECT_TRUE(result.exit_code == 0 || result.exit_code == 3) << result.err;
    std::ifstream in(dir / name / "run.json");
    std::stringstream text;
    text << in.rdbuf();
    std::smatch match;
    const std::string json = text.str();
    return std::regex_search(json, match, std::regex(R"re("mode": "([a-z]+)")re"))
               ? match[1].str()
               : std::string("none");
  };
  const std::string loop5 = "map '" + kLoop5 + "' --max-scans 5 --particles 5";
  EXPECT_EQ(mode_of(loop5, "default"), "flat");
  EXPECT_EQ(mode_of(loop5 + " --hierarchical", "hierarchical"), "hierarchical");
  const fs::path config = dir / "hierarchical.yaml";
  std::ofstream(config) << "filter: {mode: hierarchical}\n";
  EXPECT_EQ(mode_of(loop5 + " --config '" + config.string() + "'", "config"), "hierarchical");
  EXPECT_EQ(mode_of(loop5 + " --config '" + config.string() + "' --flat", "config_flat"), "flat");
  const std::string tiny = "run scenarios/tiny_room.yaml --max-scans 5 --particles 5";
  EXPECT_EQ(mode_of(tiny, "block"), "flat");
  EXPECT_EQ(mode_of(tiny + " --hierarchical", "flag"), "hierarchical");
  const CommandResult both =
      RunDpslam(loop5 + " --flat --hierarchical -o '" + (dir / "both").string() + "'");
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
  fs::remove_all(dir);
}

// Runs `dpslam ARGUMENTS...` with stderr (and stdout) on a pseudo-terminal; returns what it
// wrote there.
std::string RunOnATerminal(const std::vector<std::string>& arguments) {
  std::vector<char*> argv{const_cast<char*>(DPSLAM_BINARY)};
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  int terminal = -1;
  const pid_t child = ::forkpty(&terminal, nullptr, nullptr, nullptr);
  if (child == 0) {
    ::execv(DPSLAM_BINARY, argv.data());
    ::_exit(127);
  }
  std::string output;
  char buffer[4096];
  for (ssize_t n; (n = ::read(terminal, buffer, sizeof buffer)) > 0;) output.append(buffer, n);
  ::close(terminal);
  ::waitpid(child, nullptr, 0);
  return output;
}

TEST(CliConventionTest, TheProgressLineTakesItsTotalFromAQuickCount) {
  const fs::path dir = TempDir("progress");
  const std::string crisp = kEvalData + "crisp.log";  // two scans
  // No --max-scans: the total comes from counting the log's laser lines.
  const std::string shown =
      RunOnATerminal({"map", crisp, "--particles", "2", "-o", (dir / "a").string()});
  EXPECT_NE(shown.find("\rmap: 2/2 scans (100.0 %), "), std::string::npos) << shown;
  EXPECT_NE(shown.find(" elapsed"), std::string::npos) << shown;
  const std::string limited = RunOnATerminal(
      {"map", crisp, "--particles", "2", "--max-scans", "1", "-o", (dir / "b").string()});
  EXPECT_NE(limited.find("\rmap: 1/1 scans (100.0 %), "), std::string::npos) << limited;
  // Quiet on a terminal with -q, and when stderr is no terminal.
  const std::string quiet =
      RunOnATerminal({"map", crisp, "--particles", "2", "-q", "-o", (dir / "c").string()});
  EXPECT_EQ(quiet.find("scans ("), std::string::npos) << quiet;
  const CommandResult piped =
      RunDpslam("map " + crisp + " --particles 2 -o '" + (dir / "d").string() + "'");
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err.find("scans ("), std::string::npos) << piped.err;
  fs::remove_all(dir);
}

TEST(CliConventionTest, InfoMarksAssumedValuesAndAPileOfIdenticalReadings) {
  const std::string aces = std::string(DPSLAM_SHARED_DATA_DIR) + "/carmen/aces-corrected.log.gz";
  const CommandResult text = RunDpslam("info '" + aces + "'");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("max range:       81.91 m (assumed for every scan: no PARAM "
                          "robot_front_laser_max before them)"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("likely no return: 620 readings at exactly 50.00 m"), std::string::npos)
      << text.out;
  const CommandResult json = RunDpslam("info --json '" + aces + "'");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_NE(json.out.find("\"assumed\": true"), std::string::npos) << json.out;
  EXPECT_NE(json.out.find("\"likely_no_return\": {\n    \"range_m\": 50.0,\n    \"readings\": 620"),
            std::string::npos)
      << json.out;
  const CommandResult native = RunDpslam("info '" + kLoop5 + "'");
  EXPECT_NE(native.out.find("8.18 m (assumed: the DP-SLAM native format's convention)"),
            std::string::npos)
      << native.out;
  EXPECT_EQ(native.out.find("likely no return"), std::string::npos) << native.out;
}

}  // namespace
