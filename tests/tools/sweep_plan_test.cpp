// The plan of `dpslam sweep` (issue 14): the cross product, stable input hashes, overrides
// applied to the scenario and its slam: block, and bad overrides reported at their line.

#include "cli/sweep_plan.hpp"

#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dpslam/error.hpp"

namespace dpslam::cli {
namespace {

namespace fs = std::filesystem;

const fs::path kSweepData = fs::path(DPSLAM_TEST_DATA_DIR) / "sweep";

// Writes a sweep file next to the test sweeps (so that its relative paths work) and removes it.
class TempSweep {
 public:
  explicit TempSweep(const std::string& text)
      : path_(kSweepData /
              ("tmp_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".yaml")) {
    std::ofstream(path_) << text;
  }
  ~TempSweep() { fs::remove(path_); }
  const fs::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

constexpr const char* kTwoByTwo = R"(name: t
scenarios: [../../../scenarios/tiny_room.yaml, tiny_turn.yaml]
seeds: [1, 2]
variants:
  a: {slam: {filter: {particles: 5, samples: 50}}}
  b: {slam: {filter: {particles: 7}}, event_rates: {bump_per_m: 0.5}, odometry: {noise: ~}}
)";

YAML::Node Input(const PlannedRun& run) { return YAML::Load(run.input_yaml); }

TEST(SweepPlan, CrossProductInOrder) {
  const SweepPlan plan = MakePlan(kSweepData / "tiny.yaml", "test");
  ASSERT_EQ(plan.runs.size(), 8u);
  EXPECT_EQ(plan.scenarios, (std::vector<std::string>{"tiny_room", "tiny_turn"}));
  EXPECT_EQ(plan.variants, (std::vector<std::string>{"p5", "p10"}));
  ASSERT_EQ(plan.comparisons.size(), 1u);
  EXPECT_EQ(plan.comparisons[0], (std::pair<std::string, std::string>{"p5", "p10"}));
  const char* expected[] = {"runs/tiny_room/p5/seed-1",  "runs/tiny_room/p5/seed-2",
                            "runs/tiny_room/p10/seed-1", "runs/tiny_room/p10/seed-2",
                            "runs/tiny_turn/p5/seed-1",  "runs/tiny_turn/p5/seed-2",
                            "runs/tiny_turn/p10/seed-1", "runs/tiny_turn/p10/seed-2"};
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(plan.runs[i].index, i);
    EXPECT_EQ(plan.runs[i].dir, expected[i]);
  }
  EXPECT_EQ(plan.slurm.time, "00:05:00");
  EXPECT_EQ(plan.slurm.extra, (std::vector<std::string>{"--nice=10"}));
}

TEST(SweepPlan, SeedsGoToTheSimulationAndTheFilter) {
  const SweepPlan plan = MakePlan(kSweepData / "tiny.yaml", "test");
  for (const PlannedRun& run : plan.runs) {
    const YAML::Node input = Input(run);
    EXPECT_EQ(input["seed"].as<std::uint64_t>(), run.seed);
    EXPECT_EQ(input["slam"]["filter"]["seed"].as<std::uint64_t>(), run.seed);
    EXPECT_EQ(run.filter_seed, run.seed);
    EXPECT_EQ(input["name"].as<std::string>(), run.scenario);
    EXPECT_TRUE(fs::path(input["world"].as<std::string>()).is_absolute());
  }
}

TEST(SweepPlan, SeedRangesOffsetsAndAFixedFilterSeed) {
  const TempSweep range("scenarios: [tiny_turn.yaml]\nseeds: {from: 4, to: 6}\nfilter_seed: 9\n");
  const SweepPlan by_range = MakePlan(range.path(), "test");
  ASSERT_EQ(by_range.runs.size(), 3u);
  EXPECT_EQ(by_range.runs[2].seed, 6u);
  EXPECT_EQ(by_range.runs[2].filter_seed, 9u);
  EXPECT_EQ(Input(by_range.runs[2])["slam"]["filter"]["seed"].as<int>(), 9);
  const TempSweep offsets("scenarios: [tiny_turn.yaml]\nseeds: {offsets: [0, 100]}\n");
  const SweepPlan by_offset = MakePlan(offsets.path(), "test");
  ASSERT_EQ(by_offset.runs.size(), 2u);
  EXPECT_EQ(by_offset.runs[0].seed, 3u);  // tiny_turn's own seed
  EXPECT_EQ(by_offset.runs[1].seed, 103u);
  EXPECT_EQ(by_offset.variants, (std::vector<std::string>{"default"}));
  EXPECT_TRUE(by_offset.comparisons.empty());
}

TEST(SweepPlan, OverridesMergeIntoTheScenarioAndItsSlamBlock) {
  const TempSweep sweep(kTwoByTwo);
  const SweepPlan plan = MakePlan(sweep.path(), "test");
  ASSERT_EQ(plan.runs.size(), 8u);
  const YAML::Node a = Input(plan.runs[0]);  // tiny_room, a, seed 1
  EXPECT_EQ(a["slam"]["filter"]["particles"].as<int>(), 5);
  EXPECT_EQ(a["slam"]["filter"]["samples"].as<int>(), 50);
  EXPECT_EQ(a["slam"]["laser"]["sigma_m"].as<double>(), 0.05);  // the scenario's, kept
  const YAML::Node b = Input(plan.runs[2]);                     // tiny_room, b, seed 1
  EXPECT_EQ(b["slam"]["filter"]["particles"].as<int>(), 7);
  EXPECT_EQ(b["slam"]["filter"]["samples"].as<int>(), 200);  // tiny_room's own
  EXPECT_EQ(b["event_rates"]["bump_per_m"].as<double>(), 0.5);
  EXPECT_FALSE(b["odometry"]["noise"]) << "null removes the key";
  EXPECT_EQ(b["odometry"]["rate_hz"].as<double>(), 20.0);
}

TEST(SweepPlan, HashesAreStableAndFollowTheInputs) {
  const TempSweep sweep(kTwoByTwo);
  const SweepPlan first = MakePlan(sweep.path(), "test");
  const SweepPlan again = MakePlan(sweep.path(), "test");
  const TempSweep commented(std::string("# a comment changes nothing\n") + kTwoByTwo);
  const SweepPlan with_comment = MakePlan(commented.path(), "test");
  for (std::size_t i = 0; i < first.runs.size(); ++i) {
    EXPECT_EQ(first.runs[i].input_hash.size(), 64u);
    EXPECT_EQ(first.runs[i].input_hash, again.runs[i].input_hash);
    EXPECT_EQ(first.runs[i].input_hash, with_comment.runs[i].input_hash);
    for (std::size_t j = 0; j < i; ++j) {
      EXPECT_NE(first.runs[i].input_hash, first.runs[j].input_hash) << i << " vs " << j;
    }
  }
  const SweepPlan other_version = MakePlan(sweep.path(), "test2");
  EXPECT_NE(other_version.runs[0].input_hash, first.runs[0].input_hash);
  std::string changed = kTwoByTwo;
  changed.replace(changed.find("particles: 5"), 12, "particles: 6");
  const TempSweep edited(changed);
  const SweepPlan after_edit = MakePlan(edited.path(), "test");
  EXPECT_NE(after_edit.runs[0].input_hash, first.runs[0].input_hash);  // variant a changed
  EXPECT_EQ(after_edit.runs[2].input_hash, first.runs[2].input_hash);  // variant b did not
}

// Expects MakePlan to throw an InputError naming the sweep file, `line` and `field`.
void ExpectLocatedError(const std::string& text, int line, const std::string& field) {
  const TempSweep sweep(text);
  try {
    MakePlan(sweep.path(), "test");
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), sweep.path().string()) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(SweepPlan, BadOverrideKeysAreLocatedWhenThePlanIsMade) {
  const std::string head = "scenarios: [tiny_turn.yaml]\nseeds: [1]\nvariants:\n";
  ExpectLocatedError(head + "  bad:\n    slam:\n      filter: {partcles: 3}\n", 6,
                     "variants.bad.slam.filter.partcles");
  ExpectLocatedError(head + "  bad:\n    laser: {beamz: 3}\n", 5, "variants.bad.laser.beamz");
  ExpectLocatedError(head + "  bad:\n    laser:\n      beams: 1\n", 6, "variants.bad.laser.beams");
  ExpectLocatedError(head + "  bad:\n    slam: {motor: {x: 1}}\n", 5, "variants.bad.slam.motor");
  ExpectLocatedError(head + "  bad: {seed: 4}\n", 4, "variants.bad.seed");
  ExpectLocatedError(head + "  bad: {slam: {filter: {seed: 4}}}\n", 4,
                     "variants.bad.slam.filter.seed");
  ExpectLocatedError("scenarios: [tiny_turn.yaml]\nseeds: [1]\nvariant: {}\n", 3, "variant");
  ExpectLocatedError("scenarios: [nothing_*.yaml]\nseeds: [1]\n", 1, "scenarios");
  ExpectLocatedError("scenarios: [tiny_turn.yaml]\nseeds: [1, -2]\n", 2, "seeds");
  ExpectLocatedError(head + "  a: {}\ncompare: [a, z]\n", 5, "compare");
}

TEST(SweepPlan, WrittenAndReadBack) {
  const SweepPlan plan = MakePlan(kSweepData / "tiny.yaml", "test");
  const fs::path dir = fs::temp_directory_path() / ("dpslam_plan_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  WritePlan(plan, dir);
  const SweepPlan back = ReadPlan(dir);
  ASSERT_EQ(back.runs.size(), plan.runs.size());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    EXPECT_EQ(back.runs[i].dir, plan.runs[i].dir);
    EXPECT_EQ(back.runs[i].input_hash, plan.runs[i].input_hash);
    EXPECT_EQ(back.runs[i].expect, plan.runs[i].expect);
    std::ifstream in(dir / plan.runs[i].dir / kRunInputFile);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text, plan.runs[i].input_yaml);
    EXPECT_EQ(InputHash("test", text, dir / plan.runs[i].dir / kRunInputFile),
              plan.runs[i].input_hash);
  }
  EXPECT_EQ(back.comparisons, plan.comparisons);
  EXPECT_EQ(back.slurm.mem, "1G");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dpslam::cli
