// Library vs reference filter on the first 100 scans of the authors' loop5 log (label slow).

#include <gtest/gtest.h>

#include "testing/filter_equivalence.hpp"
#include "testing/scan_files.hpp"

namespace dpslam {
namespace {

using testing::EquivalenceCase;
using testing::EquivalenceOptions;
using testing::RunEquivalence;

class Loop5Equivalence : public ::testing::TestWithParam<EquivalenceCase> {};

TEST_P(Loop5Equivalence, LibraryMatchesReferenceOnTheFirst100Scans) {
  const auto scans = testing::ReadScans(testing::Loop5Path(), 100);
  ASSERT_EQ(scans.size(), 100u);
  std::size_t max_kept = 0;
  RunEquivalence(scans,
                 EquivalenceOptions(GetParam().particles, GetParam().samples, GetParam().seed),
                 &max_kept);
  if (GetParam().particles > 1) {
    EXPECT_GT(max_kept, 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, Loop5Equivalence,
                         ::testing::Values(EquivalenceCase{1, 10, 1}, EquivalenceCase{1, 10, 2},
                                           EquivalenceCase{5, 50, 1}, EquivalenceCase{5, 30, 2},
                                           EquivalenceCase{50, 60, 1}, EquivalenceCase{50, 100, 3}),
                         testing::CaseTestName);

}  // namespace
}  // namespace dpslam
