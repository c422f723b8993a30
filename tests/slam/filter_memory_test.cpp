// The filters' memory budget (FilterOptions::max_memory_bytes): what grows with the particles,
// the step's proposals and traces and the map's entries, is refused with MemoryBudgetError
// before it is allocated, never left to bad_alloc or the OOM killer.

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "dpslam/filter/flat_filter.hpp"
#include "dpslam/filter/hierarchical_filter.hpp"
#include "dpslam/memory_budget.hpp"
#include "testing/filter_equivalence.hpp"
#include "testing/synthetic_scans.hpp"

namespace dpslam {
namespace {

// The message of the MemoryBudgetError that feeding `scans` to `filter` ends with; nullopt if
// every scan is taken.
template <class Filter>
std::optional<std::string> BudgetErrorOf(Filter& filter, const std::vector<LaserScan>& scans) {
  try {
    for (const LaserScan& scan : scans) filter.ProcessScan(scan);
  } catch (const MemoryBudgetError& e) {
    return e.what();
  }
  return std::nullopt;
}

SlamOptions ManyParticles(FilterMode mode) {
  // 20,000 particles and 200,000 proposals of 181 beams: about 250 MB of scratch a step
  // (traces alone 20,000 x 181 x 48 bytes), far past 64 MiB.
  SlamOptions options;
  options.filter.mode = mode;
  options.filter.particles = 20000;
  options.filter.samples = 200000;
  options.filter.max_memory_bytes = std::uint64_t{64} << 20;
  options.hierarchy.particles = 20000;
  options.hierarchy.samples = 200000;
  return options;
}

// The refusal that five scans of the synthetic room end with for ManyParticles(mode) ("" if
// none).
template <class Filter>
std::string RefusalWithManyParticles(FilterMode mode) {
  testing::SyntheticLogOptions log_options;
  log_options.scans = 5;
  const auto log = testing::MakeSyntheticLog(log_options);
  Filter filter(ManyParticles(mode));
  return BudgetErrorOf(filter, log.scans).value_or("");
}

TEST(FilterMemoryTest, TheFlatFiltersStepIsRefusedBeforeItsProposalsAreAllocated) {
  const std::string error = RefusalWithManyParticles<FlatFilter>(FilterMode::kFlat);
  EXPECT_NE(error.find("the step's proposals and traces"), std::string::npos) << error;
  EXPECT_NE(error.find("above the memory budget of 64 MiB"), std::string::npos) << error;
}

TEST(FilterMemoryTest, TheHierarchicalFiltersScanLevelIsRefusedLikewise) {
  const std::string error =
      RefusalWithManyParticles<HierarchicalFilter>(FilterMode::kHierarchical);
  EXPECT_NE(error.find("the step's proposals and traces"), std::string::npos) << error;
}

TEST(FilterMemoryTest, TheMapsEntriesAreRefusedAsTheyGrow) {
  // 500 particles fit a step's scratch (about 6 MB) but not, after a few steps of 181 beams of
  // up to 80 cells each, their lineages' entries in 24 MiB.
  testing::SyntheticLogOptions log_options;
  log_options.scans = 12;
  const auto log = testing::MakeSyntheticLog(log_options);
  SlamOptions options;
  options.filter.particles = 500;
  options.filter.samples = 1000;
  options.filter.max_memory_bytes = std::uint64_t{24} << 20;
  FlatFilter filter(options);
  const std::optional<std::string> error = BudgetErrorOf(filter, log.scans);
  ASSERT_TRUE(error.has_value()) << "500 lineages' entries fit in 24 MiB";
  EXPECT_TRUE(error->find("the map's observation entries") != std::string::npos ||
              error->find("the ancestry tree's entry lists") != std::string::npos)
      << *error;
}

}  // namespace
}  // namespace dpslam
