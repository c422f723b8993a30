#include "dpslam/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace dpslam {
namespace {

constexpr double kPi = std::numbers::pi;

Pose2 RandomPose(std::mt19937& prng) {
  std::uniform_real_distribution<double> position(-50.0, 50.0);
  std::uniform_real_distribution<double> angle(-3.0 * kPi, 3.0 * kPi);
  return {position(prng), position(prng), angle(prng)};
}

void ExpectPoseNear(const Pose2& a, const Pose2& b, double tolerance) {
  EXPECT_NEAR(a.x, b.x, tolerance);
  EXPECT_NEAR(a.y, b.y, tolerance);
  EXPECT_NEAR(AngleDifference(a.theta, b.theta), 0.0, tolerance);
}

TEST(WrapAngleTest, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), -kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), -kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), -kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2.0 * kPi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(WrapAngle(-2.0 * kPi - 0.5), -0.5, 1e-12);
  EXPECT_NEAR(WrapAngle(kPi - 1e-9), kPi - 1e-9, 1e-15);
  EXPECT_NEAR(WrapAngle(-kPi + 1e-9), -kPi + 1e-9, 1e-15);
}

TEST(WrapAngleTest, RandomAnglesLandInRangeAndKeepTheirDirection) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> angle(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = angle(prng);
    const double w = WrapAngle(a);
    ASSERT_GE(w, -kPi);
    ASSERT_LT(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(AngleDifferenceTest, AcrossTheWrap) {
  EXPECT_NEAR(AngleDifference(kPi - 0.1, -kPi + 0.1), -0.2, 1e-12);
  EXPECT_NEAR(AngleDifference(-kPi + 0.1, kPi - 0.1), 0.2, 1e-12);
}

TEST(Pose2Test, IdentityIsNeutral) {
  std::mt19937 prng(42);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(prng);
    ExpectPoseNear(a * Pose2{}, a, 1e-12);
    ExpectPoseNear(Pose2{} * a, a, 1e-12);
  }
}

TEST(Pose2Test, InverseUndoesComposition) {
  std::mt19937 prng(42);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(prng);
    ExpectPoseNear(a * a.Inverse(), Pose2{}, 1e-9);
    ExpectPoseNear(a.Inverse() * a, Pose2{}, 1e-9);
    ExpectPoseNear(a.Inverse().Inverse(), a, 1e-9);
  }
}

TEST(Pose2Test, CompositionIsAssociative) {
  std::mt19937 prng(42);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(prng);
    const Pose2 b = RandomPose(prng);
    const Pose2 c = RandomPose(prng);
    ExpectPoseNear((a * b) * c, a * (b * c), 1e-9);
  }
}

TEST(Pose2Test, BetweenRecoversTheRelativeMotion) {
  std::mt19937 prng(42);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = RandomPose(prng);
    const Pose2 b = RandomPose(prng);
    ExpectPoseNear(a * Between(a, b), b, 1e-9);
  }
}

TEST(Pose2Test, CompositionMatchesHandComputedValue) {
  const Pose2 a{1.0, 2.0, kPi / 2.0};
  const Pose2 b{3.0, 0.0, kPi / 2.0};
  // b's x axis points along a's y axis: 3 m ahead of a in a's frame is +y in the world.
  ExpectPoseNear(a * b, Pose2{1.0, 5.0, -kPi}, 1e-12);
  const Point2 p = a * Point2{1.0, 0.0};
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 3.0, 1e-12);
}

TEST(Pose2Test, CompositionWrapsHeadingAtPi) {
  const Pose2 a{0.0, 0.0, kPi - 0.1};
  const Pose2 b{0.0, 0.0, 0.3};
  const Pose2 c = a * b;
  EXPECT_NEAR(c.theta, -kPi + 0.2, 1e-12);
}

}  // namespace
}  // namespace dpslam
