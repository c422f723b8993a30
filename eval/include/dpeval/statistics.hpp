#pragma once
// Summary statistics and paired tests for comparing runs over seeds (`dpslam sweep`, issue 14).
// The tests are exact: the sign test from the binomial distribution, the Wilcoxon signed-rank
// test from the permutation distribution of the signed ranks (Wilcoxon 1945; with tied
// absolute differences given their mean rank, conditional on those ties), both two-sided, with
// zero differences dropped.

#include <cstddef>
#include <optional>
#include <span>

namespace dpeval {

struct SampleSummary {
  std::size_t count = 0;
  double mean = 0.0;
  std::optional<double> sd;  // sample standard deviation (n - 1); nullopt for fewer than 2
  double min = 0.0;
  double median = 0.0;  // the mean of the two middle values for an even count
  double max = 0.0;
  double q1 = 0.0;  // quartiles by linear interpolation between order statistics (R type 7)
  double q3 = 0.0;
};

// Summary of `values` (all zeros for an empty span).
SampleSummary Summarise(std::span<const double> values);

// The value at quantile `p` in [0, 1] of sorted values (linear interpolation, R type 7).
double Quantile(std::span<const double> sorted, double p);

// Two-sided exact sign test: `wins` of `wins + losses` non-tied pairs went one way; the
// p-value of so many or more extreme under a fair coin. 1 when there are no pairs.
double SignTestPValue(std::size_t wins, std::size_t losses);

// Two-sided exact Wilcoxon signed-rank test of `differences` against a centre of 0. Zeros are
// dropped; 1 when nothing is left.
double WilcoxonSignedRankPValue(std::span<const double> differences);

// B against A over the same seeds: the differences b[i] - a[i].
struct PairedComparison {
  std::size_t pairs = 0;
  std::size_t b_better = 0;  // pairs where B is better (in the metric's direction)
  std::size_t a_better = 0;
  std::size_t ties = 0;
  double b_better_share = 0.0;  // b_better / pairs (0 for no pairs)
  double mean_difference = 0.0;
  double median_difference = 0.0;
  double sign_test_p = 1.0;
  double wilcoxon_p = 1.0;
};

// Compares paired samples (`a` and `b` of equal length, pair i from the same seed).
// `higher_is_better` gives the metric's direction (dpeval::HigherIsBetter).
PairedComparison ComparePaired(std::span<const double> a, std::span<const double> b,
                               bool higher_is_better);

}  // namespace dpeval
