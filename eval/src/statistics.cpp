#include "dpeval/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace dpeval {

double Quantile(std::span<const double> sorted, double p) {
  if (sorted.empty()) return 0.0;
  const double h = p * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

SampleSummary Summarise(std::span<const double> values) {
  SampleSummary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const double n = static_cast<double>(sorted.size());
  s.mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / n;
  if (sorted.size() >= 2) {
    double squares = 0.0;
    for (double v : sorted) squares += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(squares / (n - 1.0));
  }
  s.min = sorted.front();
  s.max = sorted.back();
  s.median = Quantile(sorted, 0.5);
  s.q1 = Quantile(sorted, 0.25);
  s.q3 = Quantile(sorted, 0.75);
  return s;
}

double SignTestPValue(std::size_t wins, std::size_t losses) {
  const std::size_t n = wins + losses;
  if (n == 0) return 1.0;
  const std::size_t k = std::min(wins, losses);
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in log space so that large n does not overflow.
  double tail = 0.0;
  for (std::size_t i = 0; i <= k; ++i) {
    const double log_term =
        std::lgamma(static_cast<double>(n) + 1.0) - std::lgamma(static_cast<double>(i) + 1.0) -
        std::lgamma(static_cast<double>(n - i) + 1.0) - static_cast<double>(n) * std::log(2.0);
    tail += std::exp(log_term);
  }
  return std::min(1.0, 2.0 * tail);
}

double WilcoxonSignedRankPValue(std::span<const double> differences) {
  std::vector<double> d;
  for (double v : differences) {
    if (!std::isfinite(v)) throw std::invalid_argument("WilcoxonSignedRankPValue: not a number");
    if (v != 0.0) d.push_back(v);
  }
  const std::size_t n = d.size();
  if (n == 0) return 1.0;
  // Mid-ranks of |d|, doubled so that they are integers.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t i, std::size_t j) { return std::abs(d[i]) < std::abs(d[j]); });
  std::vector<std::size_t> rank2(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && std::abs(d[order[j + 1]]) == std::abs(d[order[i]])) ++j;
    for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = i + j + 2;  // 2 x mean of i+1..j+1
    i = j + 1;
  }
  std::size_t observed = 0, total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    total += rank2[i];
    if (d[i] > 0.0) observed += rank2[i];
  }
  // Null distribution of the positive rank sum: every sign equally likely, independently.
  std::vector<double> probability(total + 1, 0.0);
  probability[0] = 1.0;
  std::size_t reach = 0;
  for (std::size_t r : rank2) {
    reach += r;
    for (std::size_t s = reach + 1; s-- > 0;) {  // downwards: each rank is used once
      const double with = s >= r ? probability[s - r] : 0.0;
      probability[s] = 0.5 * (probability[s] + with);
    }
  }
  double lower = 0.0, upper = 0.0;
  for (std::size_t s = 0; s <= total; ++s) {
    if (s <= observed) lower += probability[s];
    if (s >= observed) upper += probability[s];
  }
  return std::min(1.0, 2.0 * std::min(lower, upper));
}

PairedComparison ComparePaired(std::span<const double> a, std::span<const double> b,
                               bool higher_is_better) {
  if (a.size() != b.size()) throw std::invalid_argument("ComparePaired: unequal sample sizes");
  PairedComparison c;
  c.pairs = a.size();
  std::vector<double> differences;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double d = b[i] - a[i];
    differences.push_back(d);
    if (d == 0.0) {
      ++c.ties;
    } else if ((d > 0.0) == higher_is_better) {
      ++c.b_better;
    } else {
      ++c.a_better;
    }
  }
  if (c.pairs == 0) return c;
  c.b_better_share = static_cast<double>(c.b_better) / static_cast<double>(c.pairs);
  const SampleSummary summary = Summarise(differences);
  c.mean_difference = summary.mean;
  c.median_difference = summary.median;
  c.sign_test_p = SignTestPValue(c.b_better, c.a_better);
  c.wilcoxon_p = WilcoxonSignedRankPValue(differences);
  return c;
}

}  // namespace dpeval
