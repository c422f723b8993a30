// dpslam::FitMotionModel on synthetic increments drawn from known motion models.

#include "dpslam/filter/motion_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

namespace {

using dpslam::MotionPair;
using dpslam::MotionModelOptions;
using dpslam::OdometryIncrement;
using dpslam::Pose2;

constexpr double kCellsPerM = 35.0;

// n increments like a gated log's (0.05-0.15 m forward or back, turns up to 0.3 rad), each with
// a true motion drawn from `model`.
std::vector<MotionPair> Synthetic(const MotionModelOptions& model, std::size_t n,
                                  std::uint64_t seed) {
  std::mt19937 prng(seed);
  std::uniform_real_distribution<double> distance_m(0.05, 0.15), turn(-0.3, 0.3), u(0.0, 1.0);
  dpslam::Random rng(seed + 1);
  std::vector<MotionPair> pairs;
  for (std::size_t i = 0; i < n; ++i) {
    OdometryIncrement inc;
    inc.distance_cells = distance_m(prng) * kCellsPerM * (u(prng) < 0.1 ? -1.0 : 1.0);
    inc.turn_rad = turn(prng);
    pairs.push_back(
        {inc, dpslam::SampleMotion(dpslam::ComputeMotionDistribution(model, inc), rng)});
  }
  return pairs;
}

MotionModelOptions KnownModel() {
  MotionModelOptions m;
  m.mean_c_d = 0.004, m.mean_c_t = -0.02;
  m.mean_d_d = 0.997, m.mean_d_t = 0.05;
  m.mean_t_d = 0.0002, m.mean_t_t = 1.01;
  m.sigma_c_d = 0.02, m.sigma_c_t = 0.3;
  m.sigma_d_d = 0.03, m.sigma_d_t = 0.2;
  m.sigma_t_d = 0.0005, m.sigma_t_t = 0.02;
  m.min_sigma_c_cells = m.min_sigma_d_cells = m.min_sigma_t_rad = 0.0;
  return m;
}

dpslam::MotionFitOptions NoMinimumFloors() {
  dpslam::MotionFitOptions o;
  o.min_floor_c_cells = o.min_floor_d_cells = o.min_floor_t_rad = 0.0;
  return o;
}

TEST(MotionFitTest, MotionBetweenInvertsApplyMotion) {
  std::mt19937 prng(42);
  std::uniform_real_distribution<double> xy(-20.0, 20.0), angle(-3.14159, 3.14159),
      step(-10.0, 10.0), turn(-3.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 from{xy(prng), xy(prng), angle(prng)};
    const dpslam::MotionSample motion{step(prng), step(prng), turn(prng)};
    const Pose2 to = dpslam::ApplyMotion(from, motion, kCellsPerM);
    const dpslam::MotionSample back = dpslam::MotionBetween(from, to, kCellsPerM);
    EXPECT_NEAR(back.c_cells, motion.c_cells, 1e-9);
    EXPECT_NEAR(back.d_cells, motion.d_cells, 1e-9);
    EXPECT_NEAR(back.t_rad, motion.t_rad, 1e-12);
  }
}

TEST(MotionFitTest, RecoversKnownMeansAndDeviations) {
  const MotionModelOptions known = KnownModel();
  const dpslam::MotionFitResult fit =
      dpslam::FitMotionModel(Synthetic(known, 40000, 7), NoMinimumFloors());
  const MotionModelOptions& m = fit.model;
  EXPECT_EQ(fit.pairs, 40000u);
  EXPECT_NEAR(m.mean_c_d, known.mean_c_d, 0.002);
  EXPECT_NEAR(m.mean_c_t, known.mean_c_t, 0.01);
  EXPECT_NEAR(m.mean_d_d, known.mean_d_d, 0.002);
  EXPECT_NEAR(m.mean_d_t, known.mean_d_t, 0.01);
  EXPECT_NEAR(m.mean_t_d, known.mean_t_d, 0.0001);
  EXPECT_NEAR(m.mean_t_t, known.mean_t_t, 0.001);
  // Deviations within 5 % of the truth (the consistency step may widen them by a little).
  EXPECT_NEAR(m.sigma_c_d, known.sigma_c_d, 0.05 * known.sigma_c_d);
  EXPECT_NEAR(m.sigma_c_t, known.sigma_c_t, 0.05 * known.sigma_c_t);
  EXPECT_NEAR(m.sigma_d_d, known.sigma_d_d, 0.05 * known.sigma_d_d);
  EXPECT_NEAR(m.sigma_d_t, known.sigma_d_t, 0.05 * known.sigma_d_t);
  EXPECT_NEAR(m.sigma_t_d, known.sigma_t_d, 0.05 * known.sigma_t_d);
  EXPECT_NEAR(m.sigma_t_t, known.sigma_t_t, 0.05 * known.sigma_t_t);
  EXPECT_NEAR(fit.consistency.d_cells, 1.0, 0.05);
  EXPECT_NEAR(fit.consistency.t_rad, 1.0, 0.05);
  EXPECT_LT(m.min_sigma_d_cells, 0.05);
}

TEST(MotionFitTest, ConstantNoiseBecomesTheFloor) {
  MotionModelOptions known = KnownModel();
  known.sigma_c_d = known.sigma_c_t = known.sigma_d_d = known.sigma_d_t = 0.0;
  known.sigma_t_d = known.sigma_t_t = 0.0;
  known.min_sigma_c_cells = 0.4;
  known.min_sigma_d_cells = 0.6;
  known.min_sigma_t_rad = 0.01;
  const MotionModelOptions m =
      dpslam::FitMotionModel(Synthetic(known, 40000, 11), NoMinimumFloors()).model;
  EXPECT_NEAR(m.min_sigma_c_cells, 0.4, 0.02);
  EXPECT_NEAR(m.min_sigma_d_cells, 0.6, 0.03);
  EXPECT_NEAR(m.min_sigma_t_rad, 0.01, 0.0005);
  EXPECT_LT(m.sigma_d_d, 0.01);
  EXPECT_LT(m.sigma_t_t, 0.002);
}

TEST(MotionFitTest, InflationScalesDeviationsAndFloorsNotMeans) {
  const std::vector<MotionPair> pairs = Synthetic(KnownModel(), 5000, 3);
  dpslam::MotionFitOptions twice;
  twice.sigma_scale = 2.0;
  const MotionModelOptions one = dpslam::FitMotionModel(pairs).model;
  const MotionModelOptions two = dpslam::FitMotionModel(pairs, twice).model;
  EXPECT_DOUBLE_EQ(two.mean_d_d, one.mean_d_d);
  EXPECT_DOUBLE_EQ(two.mean_t_t, one.mean_t_t);
  EXPECT_DOUBLE_EQ(two.sigma_d_d, 2.0 * one.sigma_d_d);
  EXPECT_DOUBLE_EQ(two.sigma_c_t, 2.0 * one.sigma_c_t);
  EXPECT_DOUBLE_EQ(two.min_sigma_t_rad, 2.0 * one.min_sigma_t_rad);
  // The default minimum floors hold.
  EXPECT_GE(one.min_sigma_d_cells, dpslam::MotionFitOptions{}.min_floor_d_cells);
  EXPECT_GE(one.min_sigma_t_rad, dpslam::MotionFitOptions{}.min_floor_t_rad);
}

TEST(MotionFitTest, HeavyTailsWidenTheModel) {
  std::vector<MotionPair> pairs = Synthetic(KnownModel(), 5000, 5);
  const double before = dpslam::FitMotionModel(pairs, NoMinimumFloors()).model.sigma_d_d;
  for (std::size_t i = 0; i < pairs.size(); i += 50) pairs[i].truth.d_cells += 3.0;  // slips
  const dpslam::MotionFitResult fit = dpslam::FitMotionModel(pairs, NoMinimumFloors());
  EXPECT_GT(fit.consistency.d_cells, 1.0);
  EXPECT_GT(fit.model.sigma_d_d, before);
}

TEST(MotionFitTest, StraightMotionWithoutTurnsStillFits) {
  std::vector<MotionPair> pairs;
  for (int i = 0; i < 10; ++i) {
    OdometryIncrement inc{2.0 + 0.1 * i, 0.0};
    pairs.push_back({inc, {0.0, 0.99 * inc.distance_cells, 0.0}});
  }
  const MotionModelOptions m = dpslam::FitMotionModel(pairs).model;
  EXPECT_NEAR(m.mean_d_d, 0.99, 1e-12);
  EXPECT_EQ(m.mean_d_t, 0.0);
  EXPECT_NO_THROW(m.Validate());
}

TEST(MotionFitTest, GatedPairsFollowTheFiltersGate) {
  // 1 cm of odometry per scan, truth 2 % longer: a step every 5 scans (gate 0.045 m).
  std::vector<Pose2> odometry, truth;
  for (int i = 0; i <= 50; ++i) {
    odometry.push_back({0.01 * i, 0.0, 0.0});
    truth.push_back({0.0102 * i, 0.0, 0.0});
  }
  const std::vector<MotionPair> pairs =
      dpslam::GatedMotionPairs(odometry, truth, 0.045, 0.03, kCellsPerM);
  ASSERT_EQ(pairs.size(), 10u);
  EXPECT_NEAR(pairs[0].odometry.distance_cells, 0.05 * kCellsPerM, 1e-9);
  EXPECT_NEAR(pairs[0].truth.d_cells, 0.051 * kCellsPerM, 1e-9);
  EXPECT_NEAR(dpslam::FitMotionModel(pairs).model.mean_d_d, 1.02, 1e-9);
  truth.pop_back();
  EXPECT_THROW(dpslam::GatedMotionPairs(odometry, truth, 0.045, 0.03, kCellsPerM),
               std::invalid_argument);
}

TEST(MotionFitTest, TooFewPairsThrow) {
  EXPECT_THROW(dpslam::FitMotionModel(Synthetic(KnownModel(), 2, 1)), std::invalid_argument);
}

}  // namespace
