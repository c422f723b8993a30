// Tests of the linear-time resampler with the P-distinct cap (DESIGN.md section 5).

#include "dpslam/filter/resampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

namespace dpslam {
namespace {

TEST(ResamplerTest, SystematicCountsAreWithinOneOfTheExpectation) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> w(1 + trial % 37);
    for (double& x : w) x = u(prng) < 0.3 ? 0.0 : u(prng);
    w[trial % w.size()] = 0.5;
    const std::size_t s = 1 + static_cast<std::size_t>(trial) % 300;
    Random rng(static_cast<std::uint64_t>(trial));
    const ResampleResult r = Resample(w, s, w.size(), rng);
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    std::vector<std::size_t> counts(w.size(), 0);
    std::size_t sum = 0;
    for (std::size_t j = 0; j < r.kept.size(); ++j) {
      if (j > 0) {
        EXPECT_LT(r.kept[j - 1], r.kept[j]);
      }
      counts[r.kept[j]] = r.draws[j];
      EXPECT_GE(r.draws[j], 1u);
      sum += r.draws[j];
    }
    EXPECT_EQ(sum, s);
    for (std::size_t i = 0; i < w.size(); ++i) {
      if (w[i] == 0.0) {
        EXPECT_EQ(counts[i], 0u) << "a zero weight was drawn";
      }
      const double expected = static_cast<double>(s) * w[i] / total;
      EXPECT_LE(std::fabs(static_cast<double>(counts[i]) - expected), 1.0 + 1e-9);
    }
  }
}

TEST(ResamplerTest, CapKeepsExactlyPDistinctAndAllDraws) {
  std::vector<double> w(100, 1.0);
  Random rng(3);
  const ResampleResult r = Resample(w, 100, 10, rng);
  EXPECT_EQ(r.kept.size(), 10u);
  EXPECT_EQ(std::accumulate(r.draws.begin(), r.draws.end(), std::size_t{0}), 100u);
}

TEST(ResamplerTest, SingleSurvivorTakesEveryDraw) {
  std::vector<double> w = {0.0, 0.0, 2.0, 0.0};
  Random rng(1);
  const ResampleResult r = Resample(w, 40, 5, rng);
  ASSERT_EQ(r.kept.size(), 1u);
  EXPECT_EQ(r.kept[0], 2u);
  EXPECT_EQ(r.draws[0], 40u);
}

TEST(ResamplerTest, RejectsBadArguments) {
  Random rng(1);
  std::vector<double> zeros = {0.0, 0.0};
  std::vector<double> negative = {1.0, -1.0};
  std::vector<double> ok = {1.0};
  EXPECT_THROW(Resample(zeros, 3, 1, rng), std::invalid_argument);
  EXPECT_THROW(Resample(negative, 3, 1, rng), std::invalid_argument);
  EXPECT_THROW(Resample(ok, 0, 1, rng), std::invalid_argument);
  EXPECT_THROW(Resample(ok, 3, 0, rng), std::invalid_argument);
}

}  // namespace
}  // namespace dpslam
