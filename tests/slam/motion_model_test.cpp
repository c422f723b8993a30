// Unit tests of the motion model (DESIGN.md section 5) and of the random streams.

#include "dpslam/filter/motion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "dpslam/random.hpp"

namespace dpslam {
namespace {

TEST(MotionModelTest, IncrementIsSignedAndTurnsAreNotClipped) {
  const auto forward = ComputeOdometryIncrement({0, 0, 0}, {1, 0, 0}, 35.0);
  EXPECT_DOUBLE_EQ(forward.distance_cells, 35.0);
  EXPECT_DOUBLE_EQ(forward.turn_rad, 0.0);
  const auto reverse = ComputeOdometryIncrement({0, 0, 0}, {-0.5, 0, 0}, 35.0);
  EXPECT_DOUBLE_EQ(reverse.distance_cells, -17.5);
  const auto big_turn = ComputeOdometryIncrement({0, 0, 0}, {0, 0, 2.0}, 35.0);
  EXPECT_DOUBLE_EQ(big_turn.turn_rad, 2.0);  // 115 degrees: the released code wrapped at 60
  const auto across_pi = ComputeOdometryIncrement({0, 0, 3.0}, {0, 0, -3.0}, 35.0);
  EXPECT_NEAR(across_pi.turn_rad, 2.0 * M_PI - 6.0, 1e-12);
  // Reverse while facing west: moving east is backwards.
  const auto west = ComputeOdometryIncrement({0, 0, M_PI}, {0.2, 0, M_PI}, 35.0);
  EXPECT_NEAR(west.distance_cells, -7.0, 1e-12);
}

TEST(MotionModelTest, DistributionMatchesTheDukeNumbers) {
  const MotionModelOptions o = DukeMotionModel();
  const auto dist = ComputeMotionDistribution(o, {35.0, 0.1});
  EXPECT_DOUBLE_EQ(dist.mean.c_cells, -0.0107 * 35 + 0.0061 * 0.1);
  EXPECT_DOUBLE_EQ(dist.mean.d_cells, 0.9577 * 35 - 0.1731 * 0.1);
  EXPECT_DOUBLE_EQ(dist.mean.t_rad, -0.0003 * 35 + 0.9437 * 0.1);
  EXPECT_DOUBLE_EQ(dist.sigma.c_cells, 0.0630 * 35 + 2.2992 * 0.1);
  EXPECT_DOUBLE_EQ(dist.sigma.d_cells, 0.1560 * 35 + 1.9924 * 0.1);
  EXPECT_DOUBLE_EQ(dist.sigma.t_rad, 0.10);  // floor: 0.0008*35 + 0.1405*0.1 = 0.042
  const auto still = ComputeMotionDistribution(o, {0.0, 0.0});
  EXPECT_EQ(still.sigma.c_cells, 0.8);
  EXPECT_EQ(still.sigma.d_cells, 0.8);
  const auto back = ComputeMotionDistribution(o, {-35.0, 0.0});
  EXPECT_DOUBLE_EQ(back.mean.d_cells, -0.9577 * 35);
  EXPECT_DOUBLE_EQ(back.sigma.d_cells, 0.1560 * 35);
}

TEST(MotionModelTest, WithoutOutliersSamplesAreThreePlainGaussians) {
  const MotionModelOptions o;  // outlier_share 0
  const auto dist = ComputeMotionDistribution(o, {35.0, 0.1});
  Random a(7), b(7);
  for (int i = 0; i < 100; ++i) {
    const MotionSample s = SampleMotion(dist, a);
    EXPECT_EQ(s.c_cells, dist.mean.c_cells + dist.sigma.c_cells * b.Gaussian());
    EXPECT_EQ(s.d_cells, dist.mean.d_cells + dist.sigma.d_cells * b.Gaussian());
    EXPECT_EQ(s.t_rad, dist.mean.t_rad + dist.sigma.t_rad * b.Gaussian());
  }
}

// The mixture: each variable is wide with probability outlier_share. Checked by the share of
// samples beyond 6 own deviations (about 2e-9 for the Gaussian alone) and by the spread.
TEST(MotionModelTest, OutlierShareMixesInTheWideDeviationPerVariable) {
  MotionModelOptions o;
  o.outlier_share = 0.2;
  o.outlier_sigma_c_cells = 10.0;
  o.outlier_sigma_d_cells = 20.0;
  o.outlier_sigma_t_rad = 1.0;
  const auto dist = ComputeMotionDistribution(o, {35.0, 0.1});
  EXPECT_EQ(dist.outlier_share, 0.2);
  Random rng(11);
  const int n = 200000;
  int far_c = 0, far_d = 0, far_t = 0, far_all = 0;
  double sum_t2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const MotionSample s = SampleMotion(dist, rng);
    const bool c = std::fabs(s.c_cells - dist.mean.c_cells) > 6 * dist.sigma.c_cells;
    const bool d = std::fabs(s.d_cells - dist.mean.d_cells) > 6 * dist.sigma.d_cells;
    const bool t = std::fabs(s.t_rad - dist.mean.t_rad) > 6 * dist.sigma.t_rad;
    far_c += c;
    far_d += d;
    far_t += t;
    far_all += c && d && t;
    sum_t2 += (s.t_rad - dist.mean.t_rad) * (s.t_rad - dist.mean.t_rad);
  }
  // P(|N(0, 10)| > 6 * 2.43) = 0.145, so the share beyond is 0.2 * 0.145 = 0.029 for C; for D
  // P(|N(0, 20)| > 6 * 5.66) = 0.090 -> 0.018; for T P(|N(0, 1)| > 0.6) = 0.549 -> 0.110.
  EXPECT_NEAR(far_c / static_cast<double>(n), 0.2 * std::erfc(6 * dist.sigma.c_cells / 10.0 / std::sqrt(2.0)), 0.003);
  EXPECT_NEAR(far_d / static_cast<double>(n), 0.2 * std::erfc(6 * dist.sigma.d_cells / 20.0 / std::sqrt(2.0)), 0.003);
  EXPECT_NEAR(far_t / static_cast<double>(n), 0.2 * std::erfc(6 * dist.sigma.t_rad / 1.0 / std::sqrt(2.0)), 0.003);
  // Independent per variable: all three far together is the product.
  EXPECT_NEAR(far_all / static_cast<double>(n),
              (far_c / static_cast<double>(n)) * (far_d / static_cast<double>(n)) *
                  (far_t / static_cast<double>(n)), 0.0005);
  // Variance of the mixture: 0.8 sigma^2 + 0.2 outlier^2.
  const double expected_var = 0.8 * dist.sigma.t_rad * dist.sigma.t_rad + 0.2 * 1.0;
  EXPECT_NEAR(sum_t2 / n, expected_var, 0.01 * expected_var * 3);
}

TEST(MotionModelTest, OutlierShareOutsideZeroToOneIsRejected) {
  MotionModelOptions o;
  o.outlier_share = 1.5;
  try {
    o.Validate();
    FAIL() << "expected a rejection";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motion.outlier_share"), std::string::npos);
  }
  o.outlier_share = 0.3;
  o.outlier_sigma_t_rad = -1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(MotionModelTest, ApplyMotionMovesAlongTheMeanHeading) {
  const Pose2 start{1.0, 2.0, 0.0};
  const Pose2 ahead = ApplyMotion(start, {0.0, 35.0, 0.0}, 35.0);
  EXPECT_NEAR(ahead.x, 2.0, 1e-12);
  EXPECT_NEAR(ahead.y, 2.0, 1e-12);
  const Pose2 back = ApplyMotion(start, {0.0, -35.0, 0.0}, 35.0);
  EXPECT_NEAR(back.x, 0.0, 1e-12);
  const Pose2 left = ApplyMotion(start, {35.0, 0.0, 0.0}, 35.0);
  EXPECT_NEAR(left.x, 1.0, 1e-12);
  EXPECT_NEAR(left.y, 3.0, 1e-12);
  const Pose2 arc = ApplyMotion(start, {0.0, 35.0, M_PI / 2}, 35.0);
  EXPECT_NEAR(arc.x, 1.0 + std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(arc.y, 2.0 + std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(arc.theta, M_PI / 2, 1e-12);
  const Pose2 wrap = ApplyMotion({0, 0, 3.0}, {0.0, 0.0, 0.5}, 35.0);
  EXPECT_NEAR(wrap.theta, 3.5 - 2 * M_PI, 1e-12);
}

TEST(MotionModelTest, SamplesHaveTheModelsMomentsAndStreamsAreReproducible) {
  MotionDistribution dist;
  dist.mean = {1.0, 30.0, 0.2};
  dist.sigma = {0.8, 2.0, 0.1};
  double sum[3] = {0, 0, 0}, sq[3] = {0, 0, 0};
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Random rng = Random::Stream(5, 0, 1, StreamPurpose::kTest, static_cast<std::uint64_t>(i));
    const MotionSample s = SampleMotion(dist, rng);
    const double v[3] = {s.c_cells, s.d_cells, s.t_rad};
    for (int k = 0; k < 3; ++k) {
      sum[k] += v[k];
      sq[k] += v[k] * v[k];
    }
  }
  const double means[3] = {1.0, 30.0, 0.2}, sigmas[3] = {0.8, 2.0, 0.1};
  for (int k = 0; k < 3; ++k) {
    const double mean = sum[k] / n;
    const double sd = std::sqrt(sq[k] / n - mean * mean);
    EXPECT_NEAR(mean, means[k], 4.0 * sigmas[k] / std::sqrt(n)) << k;
    EXPECT_NEAR(sd, sigmas[k], 0.03 * sigmas[k]) << k;
  }
  Random a = Random::Stream(9, 0, 3, StreamPurpose::kMotion, 7);
  Random b = Random::Stream(9, 0, 3, StreamPurpose::kMotion, 7);
  Random c = Random::Stream(9, 0, 3, StreamPurpose::kMotion, 8);
  const auto va = a.NextU64();
  EXPECT_EQ(va, b.NextU64());
  EXPECT_NE(va, c.NextU64());
}

TEST(MotionModelTest, OptionsAreValidatedByName) {
  MotionModelOptions o;
  o.sigma_d_d = -1.0;
  try {
    o.Validate();
    FAIL() << "negative sigma accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motion.sigma_d_d"), std::string::npos);
  }
}

}  // namespace
}  // namespace dpslam
