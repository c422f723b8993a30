// The test that proves the data structure right (DESIGN.md section 5): with the same seed, the
// library filter (ancestry tree + observation cache) and the reference filter (a full map copy
// per particle) give identical proposals, weights, resampling choices, poses and cell
// statistics at every iteration. Doubles are compared with EXPECT_EQ, not NEAR.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

using testing::EquivalenceCase;
using testing::EquivalenceOptions;
using testing::RunEquivalence;

class SyntheticEquivalence : public ::testing::TestWithParam<EquivalenceCase> {};

TEST_P(SyntheticEquivalence, LibraryMatchesReference) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = testing::kSanitizerBuild ? 8 : (GetParam().particles >= 50 ? 20 : 40);
  const auto log = testing::MakeSyntheticLog(log_options);
  std::size_t max_kept = 0;
  RunEquivalence(log.scans,
                 EquivalenceOptions(GetParam().particles, GetParam().samples, GetParam().seed),
                 &max_kept);
  // More than one particle kept: the run exercised branching, deletion and merging.
  if (GetParam().particles > 1) {
    EXPECT_GT(max_kept, 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, SyntheticEquivalence,
                         ::testing::Values(EquivalenceCase{1, 10, 1}, EquivalenceCase{1, 10, 2},
                                           EquivalenceCase{5, 50, 1}, EquivalenceCase{5, 50, 2},
                                           EquivalenceCase{5, 20, 3}, EquivalenceCase{50, 60, 1},
                                           EquivalenceCase{50, 80, 2}));

}  // namespace
}  // namespace dpslam
