// `dpslam map --config`: YAML -> SlamOptions, unknown keys rejected with file:line:key.

#include "cli/slam_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "dpslam/error.hpp"

namespace dpslam::cli {
namespace {

TEST(SlamConfigTest, ReadsEverySectionOverTheBase) {
  SlamOptions base;
  base.filter.seed = 99;
  const SlamOptions o = ParseSlamConfigYaml(
      "laser:\n  sigma_m: 0.2\n  laser_x_m: 0.1\n  mounting_from_log: false\nmotion:\n  mean_d_d: "
      "1.0\n"
      "filter:\n  particles: 7\n  samples: 70\n  cheap_score_first: false\n",
      "test.yaml", base);
  EXPECT_EQ(o.laser.sigma_m, 0.2);
  EXPECT_EQ(o.laser.laser_x_m, 0.1);
  EXPECT_FALSE(o.laser.mounting_from_log);
  EXPECT_EQ(o.motion.mean_d_d, 1.0);
  EXPECT_EQ(o.filter.particles, 7u);
  EXPECT_EQ(o.filter.samples, 70u);
  EXPECT_FALSE(o.filter.cheap_score_first);
  EXPECT_EQ(o.filter.seed, 99u);         // kept from the base
  EXPECT_EQ(o.laser.cells_per_m, 35.0);  // default
  const auto json = SlamOptionsToJson(o);
  EXPECT_EQ(json["filter"]["particles"], 7);
  EXPECT_EQ(json["laser"]["max_range_m"], 7.95);
}

void ExpectError(const std::string& yaml, int line, const std::string& field) {
  try {
    ParseSlamConfigYaml(yaml, "bad.yaml");
    FAIL() << "accepted: " << yaml;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(SlamConfigTest, RejectsUnknownKeysBadTypesAndBadValues) {
  ExpectError("filter:\n  particles: 5\n  partcles: 5\n", 3, "filter.partcles");
  ExpectError("lasr:\n  sigma_m: 1\n", 1, "lasr");
  ExpectError("laser:\n  sigma_m: wide\n", 2, "laser.sigma_m");
  ExpectError("filter:\n  particles: -3\n", 2, "filter.particles");
  try {
    ParseSlamConfigYaml("laser:\n  sigma_m: -1\n", "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("laser.sigma_m"), std::string::npos) << e.what();
  }
}

TEST(SlamConfigTest, MotionPriorAndLearning) {
  const SlamOptions defaults = ParseSlamConfigYaml("", "empty.yaml");
  EXPECT_EQ(defaults.motion.prior, MotionPrior::kByLogFormat);
  EXPECT_EQ(defaults.motion.learn.enabled, LearnMode::kAuto);
  // The model's numbers without a prior: the model is given (a fitted block).
  EXPECT_EQ(ParseSlamConfigYaml("motion:\n  mean_d_d: 0.98\n", "t.yaml").motion.prior,
            MotionPrior::kGiven);
  EXPECT_EQ(ParseSlamConfigYaml("motion:\n  outlier_share: 0.1\n", "t.yaml").motion.prior,
            MotionPrior::kByLogFormat);
  const SlamOptions learn = ParseSlamConfigYaml(
      "motion:\n  prior: unbiased\n  learn: {enabled: false, every: 7, window: 50, "
      "min_sigma_share: 0.5, min_rate_share: 0.1, passes: 3}\n",
      "t.yaml");
  EXPECT_EQ(learn.motion.prior, MotionPrior::kUnbiased);
  EXPECT_EQ(learn.motion.learn.enabled, LearnMode::kOff);
  EXPECT_EQ(learn.motion.learn.every, 7u);
  EXPECT_EQ(learn.motion.learn.window, 50u);
  EXPECT_EQ(learn.motion.learn.min_sigma_share, 0.5);
  EXPECT_EQ(learn.motion.learn.min_rate_share, 0.1);
  EXPECT_EQ(learn.motion.learn.passes, 3u);
  EXPECT_EQ(defaults.motion.learn.passes, 2u);
  const auto json = SlamOptionsToJson(learn);
  EXPECT_EQ(json["motion"]["prior"], "unbiased");
  EXPECT_EQ(json["motion"]["learn"]["enabled"], "false");
  EXPECT_EQ(json["motion"]["learn"]["every"], 7);
  EXPECT_EQ(json["motion"]["learn"]["passes"], 3);
}

TEST(SlamConfigTest, LaserSigmaGivenOrByLogFormat) {
  EXPECT_EQ(ParseSlamConfigYaml("", "empty.yaml").laser.sigma_source,
            LaserSigmaSource::kByLogFormat);
  // A sigma without a source: given (the scenarios' fitted blocks).
  const SlamOptions given = ParseSlamConfigYaml("laser: {sigma_m: 0.05}\n", "t.yaml");
  EXPECT_EQ(given.laser.sigma_source, LaserSigmaSource::kGiven);
  EXPECT_EQ(given.laser.sigma_m, 0.05);
  EXPECT_EQ(SlamOptionsToJson(given)["laser"]["sigma_source"], "given");
  EXPECT_EQ(ParseSlamConfigYaml("laser: {sigma_m: 0.05, sigma_source: given}\n", "t.yaml")
                .laser.sigma_source,
            LaserSigmaSource::kGiven);
  EXPECT_EQ(ParseSlamConfigYaml("laser: {max_range_m: 7}\n", "t.yaml").laser.sigma_source,
            LaserSigmaSource::kByLogFormat);
  // A source that contradicts the sigma, or an unknown one, is located.
  ExpectError("laser:\n  sigma_m: 0.05\n  sigma_source: auto\n", 3, "laser.sigma_source");
  ExpectError("laser:\n  sigma_source: learned\n", 2, "laser.sigma_source");
}

TEST(SlamConfigTest, RejectsBadMotionLearning) {
  ExpectError("motion:\n  prior: duck\n", 2, "motion.prior");
  ExpectError("motion:\n  learn:\n    enabled: maybe\n", 3, "motion.learn.enabled");
  ExpectError("motion:\n  learn:\n    evry: 3\n", 3, "motion.learn.evry");
  ExpectError("motion:\n  learn: 3\n", 2, "motion.learn");
  ExpectError("motion:\n  prior: duke\n  mean_d_d: 1.0\n", 2, "motion.prior");
  ExpectError("learn:\n  every: 3\n", 1, "learn");
  // Out of range: located at the key's line (a flow map's keys share the line of `learn`).
  ExpectError("motion:\n  learn: {every: 0}\n", 2, "motion.learn.every");
  ExpectError("motion:\n  learn:\n    window: 50\n    min_sigma_share: 1.5\n", 4,
              "motion.learn.min_sigma_share");
  ExpectError("motion:\n  learn:\n    min_rate_share: -0.1\n", 3, "motion.learn.min_rate_share");
  ExpectError("motion:\n  learn:\n    inflate: .inf\n", 3, "motion.learn.inflate");
  ExpectError("motion:\n  learn:\n    passes: 0\n", 3, "motion.learn.passes");
  ExpectError("motion:\n  learn:\n    passes: 6\n", 3, "motion.learn.passes");
  ExpectError("motion:\n  learn:\n    every: 2.5\n", 3, "motion.learn.every");
  try {
    ParseSlamConfigYaml("motion:\n  learn:\n    max_sigma_factor: 0.5\n", "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is outside the allowed range [1, 1000]"),
              std::string::npos)
        << e.what();
  }
}

TEST(SlamConfigTest, LimitsAreCheckedWithTheLineOfTheKeyAndTheAllowedRange) {
  ExpectError("laser:\n  sigma_m: 0.1\n  max_range_m: 1e308\n", 3, "laser.max_range_m");
  ExpectError("filter:\n  seed: 3\n  particles: 1e12\n", 3, "filter.particles");
  ExpectError("laser:\n\n  cells_per_m: 1e6\n", 3, "laser.cells_per_m");
  ExpectError("filter:\n  particles: 2.5\n", 2, "filter.particles");
  ExpectError("motion:\n  mean_d_d: .nan\n", 2, "motion.mean_d_d");
  try {
    ParseSlamConfigYaml("filter:\n  particles: 1e12\n", "bad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is outside the allowed range [1, 100000]"),
              std::string::npos)
        << e.what();
  }
  // Counts may be written in exponent notation.
  EXPECT_EQ(ParseSlamConfigYaml("filter:\n  particles: 1e3\n", "ok.yaml").filter.particles, 1000u);
}

TEST(SlamConfigTest, AKeyGivenTwiceIsAnError) {
  ExpectError("filter:\n  particles: 5\n  particles: 6\n", 3, "filter.particles");
  ExpectError("laser: {sigma_m: 1}\nlaser: {sigma_m: 2}\n", 2, "laser");
}

// tests/data/invalid_configs: one file per failure mode (fuzzer findings among them); the
// first line reads `# expect: TEXT`, the second may read `# line: N`.
TEST(SlamConfigTest, InvalidConfigFixturesGiveTheirMessages) {
  const std::filesystem::path dir = std::filesystem::path(DPSLAM_TEST_DATA_DIR) / "invalid_configs";
  std::size_t fixtures = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    std::ifstream in(entry.path());
    std::string expect;
    std::string line;
    std::getline(in, expect);
    std::getline(in, line);
    ASSERT_EQ(expect.rfind("# expect: ", 0), 0u) << entry.path();
    expect = expect.substr(10);
    const int expected_line = line.rfind("# line: ", 0) == 0 ? std::stoi(line.substr(8)) : -1;
    ++fixtures;
    try {
      LoadSlamConfig(entry.path());
      ADD_FAILURE() << entry.path() << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), entry.path().string());
      if (expected_line >= 0) {
        EXPECT_EQ(e.line(), expected_line) << e.what();
      }
    }
  }
  EXPECT_GE(fixtures, 1u);
}

}  // namespace
}  // namespace dpslam::cli
