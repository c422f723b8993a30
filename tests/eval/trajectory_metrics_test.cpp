#include "dpeval/trajectory_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace dpeval {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = 180.0 / kPi;

// A wavy, non-degenerate path: one pose every 0.1 s, 0.1 m apart.
Trajectory WavyPath(int n = 200) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = 0.1 * i;
    const double x = s;
    const double y = 2.0 * std::sin(s / 3.0);
    const double heading = std::atan2(2.0 / 3.0 * std::cos(s / 3.0), 1.0);
    t.push_back({100.0 + 0.1 * i, {x, y, heading}});
  }
  return t;
}

// A 10 m x 10 m square loop driven counter-clockwise from (0, 0), one pose per 0.1 m, for
// `length_m` of travel (beyond 40 m it goes round again).
Trajectory SquareLoop(double length_m) {
  Trajectory t;
  const int n = static_cast<int>(std::lround(length_m / 0.1)) + 1;
  for (int i = 0; i < n; ++i) {
    const double s = std::fmod(0.1 * i, 40.0);
    const int side = static_cast<int>(s / 10.0);
    const double u = s - 10.0 * side;
    Pose2 p;
    switch (side) {
      case 0: p = {u, 0.0, 0.0}; break;
      case 1: p = {10.0, u, kPi / 2}; break;
      case 2: p = {10.0 - u, 10.0, -kPi}; break;
      default: p = {0.0, 10.0 - u, -kPi / 2}; break;
    }
    t.push_back({0.2 * i, p});
  }
  return t;
}

Trajectory Transformed(const Trajectory& t, const Pose2& a_T_b) {
  Trajectory out = t;
  for (StampedPose& p : out) p.pose = a_T_b * p.pose;
  return out;
}

TEST(PoseAtTest, ExactInterpolatedAndOutside) {
  const Trajectory t = {{1.0, {0.0, 0.0, 3.0}}, {2.0, {2.0, 4.0, -3.0}}};
  ASSERT_TRUE(PoseAt(t, 1.0 + 5e-7));
  EXPECT_EQ(*PoseAt(t, 1.0 + 5e-7), t[0].pose);
  const Pose2 mid = *PoseAt(t, 1.5);
  EXPECT_NEAR(mid.x, 1.0, 1e-12);
  EXPECT_NEAR(mid.y, 2.0, 1e-12);
  // From 3 rad to -3 rad the short way is through pi, not through 0.
  EXPECT_NEAR(std::abs(mid.theta), kPi, 1e-12);
  EXPECT_FALSE(PoseAt(t, 0.5));
  EXPECT_FALSE(PoseAt(t, 2.5));
  EXPECT_FALSE(PoseAt({}, 1.0));
}

TEST(AteTest, TrajectoryAgainstItselfIsZero) {
  const Trajectory truth = WavyPath();
  const Matching m = MatchByTimestamp(truth, truth);
  EXPECT_EQ(m.exact, truth.size());
  EXPECT_EQ(m.interpolated, 0u);
  const AteResult ate = ComputeAte(m);
  EXPECT_EQ(ate.count, truth.size());
  EXPECT_DOUBLE_EQ(*ate.rmse_m, 0.0);
  EXPECT_DOUBLE_EQ(*ate.max_m, 0.0);
  EXPECT_NEAR(*ate.aligned_rmse_m, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(*ate.heading_rmse_deg, 0.0);
}

TEST(AteTest, ConstantOffsetIsRawErrorAndAlignedAway) {
  const Trajectory truth = WavyPath();
  Trajectory estimate = truth;
  for (StampedPose& p : estimate) {
    p.pose.x += 0.3;
    p.pose.y -= 0.4;
  }
  const AteResult ate = ComputeAte(MatchByTimestamp(estimate, truth));
  EXPECT_NEAR(*ate.rmse_m, 0.5, 1e-12);
  EXPECT_NEAR(*ate.max_m, 0.5, 1e-12);
  EXPECT_NEAR(*ate.mean_m, 0.5, 1e-12);
  EXPECT_NEAR(*ate.aligned_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(*ate.aligned_max_m, 0.0, 1e-9);
  EXPECT_NEAR(ate.alignment.x, -0.3, 1e-9);
  EXPECT_NEAR(ate.alignment.y, 0.4, 1e-9);
  EXPECT_NEAR(ate.alignment.theta, 0.0, 1e-12);
}

TEST(AteTest, KnownRotationIsRemovedByAlignment) {
  const Trajectory truth = WavyPath();
  const Pose2 rotation{0.0, 0.0, 10.0 / kDeg};  // about the world origin
  const Trajectory estimate = Transformed(truth, rotation);
  const Matching m = MatchByTimestamp(estimate, truth);
  const AteResult ate = ComputeAte(m);
  // A rotation by a about the origin moves a point at radius r by 2 r sin(a / 2).
  double sum_sq = 0.0, max_e = 0.0;
  for (const StampedPose& p : truth) {
    const double e = 2.0 * std::hypot(p.pose.x, p.pose.y) * std::sin(5.0 / kDeg);
    sum_sq += e * e;
    max_e = std::max(max_e, e);
  }
  EXPECT_NEAR(*ate.rmse_m, std::sqrt(sum_sq / static_cast<double>(truth.size())), 1e-9);
  EXPECT_NEAR(*ate.max_m, max_e, 1e-9);
  EXPECT_NEAR(*ate.heading_rmse_deg, 10.0, 1e-9);
  EXPECT_NEAR(*ate.aligned_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(ate.alignment.theta, -10.0 / kDeg, 1e-12);
  EXPECT_NEAR(ate.alignment.x, 0.0, 1e-9);
  EXPECT_NEAR(ate.alignment.y, 0.0, 1e-9);
}

TEST(AteTest, AlignmentRecoversARandomRigidMotion) {
  const Trajectory truth = WavyPath();
  const Pose2 world_T_map{3.0, -7.0, 2.5};
  const Trajectory estimate = Transformed(truth, world_T_map.Inverse());
  const Pose2 found = AlignSE2(MatchByTimestamp(estimate, truth));
  EXPECT_NEAR(found.x, world_T_map.x, 1e-9);
  EXPECT_NEAR(found.y, world_T_map.y, 1e-9);
  EXPECT_NEAR(dpslam::AngleDifference(found.theta, world_T_map.theta), 0.0, 1e-12);
}

TEST(MatchTest, InterpolatesASparseEstimateAndCountsTheRest) {
  const Trajectory truth = WavyPath();
  // Every other pose of a straight-line estimate: the odd truth stamps are interpolated.
  Trajectory line, sparse;
  for (const StampedPose& p : truth) line.push_back({p.timestamp_s, {p.timestamp_s, 1.0, 0.2}});
  for (std::size_t i = 0; i < line.size(); i += 2) sparse.push_back(line[i]);
  const Matching m = MatchByTimestamp(sparse, line);
  EXPECT_EQ(m.exact, 100u);
  EXPECT_EQ(m.interpolated, 99u);
  EXPECT_EQ(m.unmatched, 1u);  // the last truth stamp is after the sparse estimate ends
  EXPECT_NEAR(*ComputeAte(m).max_m, 0.0, 1e-9);
  EXPECT_EQ(ComputeAte(MatchByTimestamp(Trajectory{}, truth)).count, 0u);
  EXPECT_FALSE(ComputeAte(MatchByTimestamp(Trajectory{}, truth)).rmse_m);
}

std::vector<Relation> RelationsFrom(const Trajectory& truth, std::size_t step) {
  std::vector<Relation> relations;
  for (std::size_t i = 0; i + step < truth.size(); i += step) {
    relations.push_back(
        {truth[i].timestamp_s, truth[i + step].timestamp_s,
         dpslam::Between(truth[i].pose, truth[i + step].pose)});
  }
  return relations;
}

TEST(RelationsTest, TruthScoresZeroAgainstItsOwnRelations) {
  const Trajectory truth = WavyPath();
  const std::vector<Relation> relations = RelationsFrom(truth, 1);
  const RelationsResult r = ComputeRelationsError(truth, relations);
  EXPECT_EQ(r.count, relations.size());
  EXPECT_EQ(r.skipped, 0u);
  EXPECT_NEAR(*r.trans_mean_m, 0.0, 1e-12);
  EXPECT_NEAR(*r.trans_std_m, 0.0, 1e-12);
  EXPECT_NEAR(*r.rot_mean_deg, 0.0, 1e-12);
  // A rigid motion of the whole estimate leaves relative motions unchanged.
  const RelationsResult moved =
      ComputeRelationsError(Transformed(truth, {5.0, 1.0, 1.0}), relations);
  EXPECT_NEAR(*moved.trans_mean_m, 0.0, 1e-9);
  EXPECT_NEAR(*moved.rot_mean_deg, 0.0, 1e-9);
}

TEST(RelationsTest, PerturbedCopyScoresKnownValues) {
  const Trajectory truth = WavyPath(101);
  const std::vector<Relation> relations = RelationsFrom(truth, 1);  // 100 relations
  ASSERT_EQ(relations.size(), 100u);
  // A jump of 0.5 m after pose 50: exactly one relation sees it, translationally.
  Trajectory jumped = truth;
  for (std::size_t i = 51; i < jumped.size(); ++i) {
    jumped[i].pose.x += 0.3;
    jumped[i].pose.y += 0.4;
  }
  const RelationsResult r = ComputeRelationsError(jumped, relations);
  EXPECT_NEAR(*r.trans_mean_m, 0.5 / 100.0, 1e-12);
  EXPECT_NEAR(*r.trans_std_m, 0.5 * std::sqrt(99.0) / 100.0, 1e-12);
  EXPECT_NEAR(*r.rot_mean_deg, 0.0, 1e-12);
  // A heading error of 2 degrees from pose 51 on, the rest of the path turning about pose 51
  // (a rigid motion of that part): only relation 50->51 is wrong, by 2 degrees, with no
  // translational error.
  const Pose2 q = truth[51].pose;
  const Pose2 p{q.x, q.y, q.theta + 2.0 / kDeg};
  Trajectory turned = truth;
  for (std::size_t i = 51; i < turned.size(); ++i) turned[i].pose = p * q.Inverse() * truth[i].pose;
  const RelationsResult t = ComputeRelationsError(turned, relations);
  EXPECT_NEAR(*t.rot_mean_deg, 2.0 / 100.0, 1e-9);
  EXPECT_NEAR(*t.rot_std_deg, 2.0 * std::sqrt(99.0) / 100.0, 1e-9);
  EXPECT_NEAR(*t.trans_mean_m, 0.0, 1e-9);
}

TEST(RelationsTest, RelationsOutsideTheEstimateAreSkipped) {
  const Trajectory truth = WavyPath();
  std::vector<Relation> relations = RelationsFrom(truth, 10);
  relations.push_back({50.0, 100.5, {}});
  relations.push_back({100.5, 500.0, {}});
  const RelationsResult r = ComputeRelationsError(truth, relations);
  EXPECT_EQ(r.skipped, 2u);
  EXPECT_EQ(r.count, relations.size() - 2);
  EXPECT_FALSE(ComputeRelationsError(Trajectory{}, relations).trans_mean_m);
}

TEST(LoopClosureTest, RevisitEventsWithTheKnownError) {
  const Trajectory truth = SquareLoop(50.0);  // back at the start after 40 m, then 10 m more
  // The estimate drifts 1 cm in x per metre travelled.
  Trajectory estimate = truth;
  for (std::size_t i = 0; i < estimate.size(); ++i) estimate[i].pose.x += 0.001 * static_cast<double>(i);
  const Matching m = MatchByTimestamp(estimate, truth);
  const LoopClosureResult lc = ComputeLoopClosureError(m);
  // The pass runs from 1 m before the start to the end (about 11 m): two pieces.
  ASSERT_EQ(lc.events.size(), 2u);
  for (const LoopClosureEvent& e : lc.events) {
    EXPECT_LE(e.true_distance_m, 1e-9);
    // Every second-lap pose sits on a first-lap pose exactly 40 m earlier: 0.4 m of drift.
    EXPECT_NEAR(e.trans_error_m, 0.4, 1e-9);
    EXPECT_NEAR(e.rot_error_deg, 0.0, 1e-9);
    EXPECT_NEAR(truth[e.later].timestamp_s - truth[e.earlier].timestamp_s, 80.0, 1e-9);
  }
  EXPECT_NEAR(*lc.trans_mean_m, 0.4, 1e-9);
  EXPECT_NEAR(*lc.trans_max_m, 0.4, 1e-9);
  EXPECT_NEAR(*lc.rot_max_deg, 0.0, 1e-9);
  // A heading error of 3 degrees at the revisits: the rotational error.
  Trajectory turned = truth;
  for (std::size_t i = 380; i < turned.size(); ++i) turned[i].pose.theta += 3.0 / kDeg;
  const LoopClosureResult r = ComputeLoopClosureError(MatchByTimestamp(turned, truth));
  ASSERT_EQ(r.events.size(), 2u);
  EXPECT_NEAR(*r.rot_mean_deg, 3.0, 1e-9);
  EXPECT_NEAR(*r.trans_max_m, 0.0, 1e-9);
  // The truth against itself closes its loops with no error.
  const LoopClosureResult self = ComputeLoopClosureError(MatchByTimestamp(truth, truth));
  ASSERT_EQ(self.events.size(), 2u);
  EXPECT_NEAR(*self.trans_max_m, 0.0, 1e-9);
}

TEST(LoopClosureTest, RetracingCountsOncePerSpacingAndAStraightLineNever) {
  // From 1 m before the first return (39 m) to the end (85 m): 46 m of retracing, 5 pieces.
  const Trajectory laps = SquareLoop(85.0);
  EXPECT_EQ(ComputeLoopClosureError(MatchByTimestamp(laps, laps)).events.size(), 5u);
  LoopClosureOptions one_per_pass;
  one_per_pass.event_spacing_m = 1e9;
  EXPECT_EQ(ComputeLoopClosureError(MatchByTimestamp(laps, laps), one_per_pass).events.size(), 1u);
  const LoopClosureResult none = ComputeLoopClosureError(MatchByTimestamp(WavyPath(), WavyPath()));
  EXPECT_TRUE(none.events.empty());
  EXPECT_FALSE(none.trans_mean_m);
}

TEST(DriftTest, LinearDriftGivesItsSlope) {
  const Trajectory truth = SquareLoop(30.0);
  Trajectory estimate = truth;
  // Error grows by 2 cm per metre travelled, in a fixed direction: 2 m per 100 m.
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    estimate[i].pose.x += 0.002 * static_cast<double>(i) * 0.6;
    estimate[i].pose.y += 0.002 * static_cast<double>(i) * 0.8;
  }
  const DriftResult d = ComputeDrift(MatchByTimestamp(estimate, truth));
  EXPECT_NEAR(d.distance_travelled_m, 30.0, 1e-9);
  EXPECT_NEAR(*d.per_100m, 2.0, 1e-9);
  EXPECT_NEAR(*d.final_error_m, 0.6, 1e-9);
  EXPECT_NEAR(*ComputeDrift(MatchByTimestamp(truth, truth)).per_100m, 0.0, 1e-12);
  // Standing still: nothing travelled, no slope.
  const Trajectory still = {{0.0, {}}, {1.0, {}}};
  EXPECT_FALSE(ComputeDrift(MatchByTimestamp(still, still)).per_100m);
}

}  // namespace
}  // namespace dpeval
