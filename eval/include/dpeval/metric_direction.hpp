#pragma once
// Which way a metric is better, and so which way a scenario's `expect:` bound points: the one
// rule shared by the bound checks of `dpslam run` and the comparisons of `dpslam sweep`.

#include <string>

namespace dpeval {

// True when `key` is a lower bound in an `expect:` block (the metric must be at least the
// bound): map_f1, map_precision, map_recall and every key ending in `_min`. Every other key is
// an upper bound (the metric must be at most the bound).
bool IsLowerBound(const std::string& key);

// True when a larger value of `metric` is better (the metrics that IsLowerBound bounds from
// below); false when a smaller value is better.
inline bool HigherIsBetter(const std::string& metric) { return IsLowerBound(metric); }

}  // namespace dpeval
