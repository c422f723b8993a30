#include "dpeval/metric_direction.hpp"

#include <gtest/gtest.h>

namespace dpeval {
namespace {

TEST(MetricDirection, ExpectBoundDirection) {
  EXPECT_TRUE(IsLowerBound("map_f1"));
  EXPECT_TRUE(IsLowerBound("map_precision"));
  EXPECT_TRUE(IsLowerBound("map_recall"));
  EXPECT_TRUE(IsLowerBound("scans_min"));
  EXPECT_FALSE(IsLowerBound("ate_rmse_m"));
  EXPECT_FALSE(IsLowerBound("map_ghost_share"));
  EXPECT_FALSE(IsLowerBound("ate_rmse_m_max"));
}

TEST(MetricDirection, HigherIsBetterFollowsTheBoundRule) {
  EXPECT_TRUE(HigherIsBetter("map_f1"));
  EXPECT_FALSE(HigherIsBetter("ate_rmse_m"));
  EXPECT_FALSE(HigherIsBetter("loop_closure_error_max_m"));
}

}  // namespace
}  // namespace dpeval
