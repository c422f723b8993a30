// Summary statistics and the paired tests of `dpslam sweep` against published values and
// against brute-force enumeration of the null distributions.

#include "dpeval/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace dpeval {
namespace {

TEST(Summarise, KnownSample) {
  const std::vector<double> values = {2, 4, 4, 4, 5, 5, 7, 9};
  const SampleSummary s = Summarise(values);
  EXPECT_EQ(s.count, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  ASSERT_TRUE(s.sd.has_value());
  EXPECT_DOUBLE_EQ(*s.sd, std::sqrt(32.0 / 7.0));  // sum of squares 32, n - 1 = 7
  EXPECT_DOUBLE_EQ(s.min, 2.0);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.max, 9.0);
  EXPECT_DOUBLE_EQ(s.q1, 4.0);  // R: quantile(x, 0.25) = 4
  EXPECT_DOUBLE_EQ(s.q3, 5.5);  // R: quantile(x, 0.75) = 5.5
}

TEST(Summarise, OneValueHasNoDeviation) {
  const std::vector<double> values = {3.5};
  const SampleSummary s = Summarise(values);
  EXPECT_EQ(s.count, 1u);
  EXPECT_FALSE(s.sd.has_value());
  EXPECT_DOUBLE_EQ(s.median, 3.5);
}

// Binomial tails: n = 10 with 9 of one sign: 2 x 11/1024; 8 of 10: 2 x 56/1024; 5 of 10: 1.
TEST(SignTest, PublishedBinomialTails) {
  EXPECT_NEAR(SignTestPValue(9, 1), 2.0 * 11.0 / 1024.0, 1e-12);
  EXPECT_NEAR(SignTestPValue(1, 9), 2.0 * 11.0 / 1024.0, 1e-12);
  EXPECT_NEAR(SignTestPValue(8, 2), 2.0 * 56.0 / 1024.0, 1e-12);
  EXPECT_DOUBLE_EQ(SignTestPValue(5, 5), 1.0);
  EXPECT_NEAR(SignTestPValue(10, 0), 2.0 / 1024.0, 1e-12);  // 10 seeds, all better: 0.00195
  EXPECT_DOUBLE_EQ(SignTestPValue(0, 0), 1.0);
}

// Hollander & Wolfe (1973), p. 29, the depression scale example of R's wilcox.test: paired,
// V = 40, one-sided p = 0.01953 (10/512), so two-sided 0.03906.
TEST(Wilcoxon, HollanderWolfeDepressionExample) {
  const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
  const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
  EXPECT_NEAR(WilcoxonSignedRankPValue(d), 2.0 * 10.0 / 512.0, 1e-12);
}

// Differences whose ranks are 1..n with the signs of `negative_ranks` negative: T- is their sum.
std::vector<double> WithNegativeRanks(int n, const std::vector<int>& negative_ranks) {
  std::vector<double> d;
  for (int r = 1; r <= n; ++r) d.push_back(r);
  for (int r : negative_ranks) d[static_cast<std::size_t>(r - 1)] = -r;
  return d;
}

// Critical values of the published tables (two-sided alpha 0.05): n = 6: T = 0; n = 8: T = 3;
// n = 10: T = 8. The p-value at the critical value is at most 0.05 and one above it is not;
// exact values: n = 8, T = 3: 2 x 5/256; n = 10, T = 8: 2 x 25/1024.
TEST(Wilcoxon, PublishedCriticalValues) {
  EXPECT_NEAR(WilcoxonSignedRankPValue(WithNegativeRanks(6, {})), 2.0 / 64.0, 1e-12);
  EXPECT_GT(WilcoxonSignedRankPValue(WithNegativeRanks(6, {1})), 0.05);
  EXPECT_NEAR(WilcoxonSignedRankPValue(WithNegativeRanks(8, {3})), 2.0 * 5.0 / 256.0, 1e-12);
  EXPECT_GT(WilcoxonSignedRankPValue(WithNegativeRanks(8, {4})), 0.05);
  EXPECT_NEAR(WilcoxonSignedRankPValue(WithNegativeRanks(10, {8})), 2.0 * 25.0 / 1024.0, 1e-12);
  EXPECT_GT(WilcoxonSignedRankPValue(WithNegativeRanks(10, {9})), 0.05);
}

// With ties and zeros, against enumeration of all 2^n sign patterns of the mid-ranks.
TEST(Wilcoxon, TiesAndZerosMatchEnumeration) {
  const std::vector<double> d = {0.5, -0.5, 1.0, 2.0, 2.0, -2.0, 0.0, 3.0, 4.5, -0.25};
  // Non-zero |d| sorted: 0.25, 0.5, 0.5, 1, 2, 2, 2, 3, 4.5 -> mid-ranks 1, 2.5, 2.5, 4, 6, 6, 6,
  // 8, 9.
  const std::vector<double> ranks = {2.5, 2.5, 4, 6, 6, 6, 8, 9, 1};
  const std::vector<bool> positive = {true, false, true, true, true, false, true, true, false};
  double observed = 0.0;
  for (std::size_t i = 0; i < ranks.size(); ++i) observed += positive[i] ? ranks[i] : 0.0;
  std::uint32_t lower = 0, upper = 0;
  const std::uint32_t patterns = 1u << ranks.size();
  for (std::uint32_t mask = 0; mask < patterns; ++mask) {
    double sum = 0.0;
    for (std::size_t i = 0; i < ranks.size(); ++i) sum += (mask >> i & 1u) ? ranks[i] : 0.0;
    lower += sum <= observed ? 1u : 0u;
    upper += sum >= observed ? 1u : 0u;
  }
  const double expected =
      std::min(1.0, 2.0 * std::min(lower, upper) / static_cast<double>(patterns));
  EXPECT_NEAR(WilcoxonSignedRankPValue(d), expected, 1e-12);
}

TEST(Wilcoxon, NothingLeftGivesOne) {
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankPValue(std::vector<double>{0.0, 0.0}), 1.0);
  EXPECT_DOUBLE_EQ(WilcoxonSignedRankPValue(std::vector<double>{}), 1.0);
}

TEST(ComparePaired, DirectionDecidesWhoIsBetter) {
  const std::vector<double> a = {0.10, 0.20, 0.30, 0.40};
  const std::vector<double> b = {0.05, 0.25, 0.10, 0.40};  // differences -0.05, +0.05, -0.2, 0
  const PairedComparison lower = ComparePaired(a, b, /*higher_is_better=*/false);
  EXPECT_EQ(lower.pairs, 4u);
  EXPECT_EQ(lower.b_better, 2u);
  EXPECT_EQ(lower.a_better, 1u);
  EXPECT_EQ(lower.ties, 1u);
  EXPECT_DOUBLE_EQ(lower.b_better_share, 0.5);
  EXPECT_NEAR(lower.mean_difference, -0.05, 1e-12);
  EXPECT_NEAR(lower.sign_test_p, 1.0, 1e-12);  // 2 of 3: 2 x P(X <= 1) = 2 x 4/8
  const PairedComparison higher = ComparePaired(a, b, /*higher_is_better=*/true);
  EXPECT_EQ(higher.b_better, 1u);
  EXPECT_EQ(higher.a_better, 2u);
}

TEST(ComparePaired, TenOfTenBetter) {
  std::vector<double> a, b;
  for (int i = 1; i <= 10; ++i) {
    a.push_back(1.0 + i);
    b.push_back(1.0 + i - 0.1 * i);
  }
  const PairedComparison c = ComparePaired(a, b, false);
  EXPECT_EQ(c.b_better, 10u);
  EXPECT_DOUBLE_EQ(c.b_better_share, 1.0);
  EXPECT_NEAR(c.sign_test_p, 2.0 / 1024.0, 1e-12);
  EXPECT_NEAR(c.wilcoxon_p, 2.0 / 1024.0, 1e-12);
}

}  // namespace
}  // namespace dpeval
