// Differential-drive kinematics against the analytic straight line and arc, and a robot driven
// into a wall stays inside the world (DESIGN.md section 4).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dpsim/scenes.hpp"
#include "dpsim/simulator.hpp"

namespace dpsim {
namespace {

// Box2D keeps positions in float: a few micrometres per metre.
constexpr double kFloatTolM = 2e-4;

Pose2 RunToEnd(const Scenario& scenario) {
  Simulator simulator(scenario, 1);
  simulator.Run({});
  return simulator.true_pose();
}

TEST(Kinematics, StraightLineMatchesAnalytic) {
  const Scenario scenario = CommandScenario(OpenWorld(), {1.0, -2.0, 0.5}, {{0.5, 0.0, 4.0}});
  const Pose2 end = RunToEnd(scenario);
  EXPECT_NEAR(end.x, 1.0 + 2.0 * std::cos(0.5), kFloatTolM);
  EXPECT_NEAR(end.y, -2.0 + 2.0 * std::sin(0.5), kFloatTolM);
  EXPECT_NEAR(end.theta, 0.5, 1e-5);
}

TEST(Kinematics, ArcMatchesAnalytic) {
  for (const double w : {0.5, -0.8, 2.0}) {
    const double v = 0.4;
    const double duration = 3.0;
    const Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{v, w, duration}});
    Simulator simulator(scenario, 1);
    // Every pose along the way lies on the circle of radius v / w about (0, v / w).
    const double radius = v / w;
    while (simulator.Step({})) {
      const Pose2 p = simulator.true_pose();
      ASSERT_NEAR(std::hypot(p.x, p.y - radius), std::abs(radius), kFloatTolM) << "w=" << w;
    }
    const Pose2 end = simulator.true_pose();
    const double turn = w * duration;
    EXPECT_NEAR(end.x, radius * std::sin(turn), kFloatTolM) << "w=" << w;
    EXPECT_NEAR(end.y, radius * (1.0 - std::cos(turn)), kFloatTolM) << "w=" << w;
    EXPECT_NEAR(end.theta, dpslam::WrapAngle(turn), 1e-4) << "w=" << w;
  }
}

TEST(Kinematics, TurnInPlaceKeepsPosition) {
  const Scenario scenario = CommandScenario(OpenWorld(), {2.0, 3.0, 0.0}, {{0.0, 1.0, 2.0}});
  const Pose2 end = RunToEnd(scenario);
  EXPECT_NEAR(end.x, 2.0, kFloatTolM);
  EXPECT_NEAR(end.y, 3.0, kFloatTolM);
  EXPECT_NEAR(end.theta, 2.0, 1e-4);
}

TEST(Kinematics, AccelerationLimitShortensTheRun) {
  Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{0.5, 0.0, 4.0}});
  scenario.robot.max_accel_mps2 = 0.5;
  const Pose2 end = RunToEnd(scenario);
  // One second of ramp at 0.5 m/s^2 loses 0.25 m against the ideal 2 m.
  EXPECT_NEAR(end.x, 1.75, 0.01);
}

TEST(Kinematics, WheelSpeedLimitCapsSpeed) {
  Scenario scenario = CommandScenario(OpenWorld(), {0.0, 0.0, 0.0}, {{2.0, 0.0, 2.0}});
  scenario.robot.max_speed_mps = 0.6;
  EXPECT_NEAR(RunToEnd(scenario).x, 1.2, 0.01);
}

TEST(Kinematics, OdometryWithoutErrorsFollowsTruth) {
  const Scenario scenario = CommandScenario(OpenWorld(), {0.5, 0.5, 1.0}, {{0.5, 0.3, 6.0}});
  Simulator simulator(scenario, 1);
  simulator.Run({});
  const Pose2 truth = simulator.true_pose();
  const Pose2 odom = simulator.odometry_pose();
  EXPECT_NEAR(odom.x, truth.x, 1e-3);
  EXPECT_NEAR(odom.y, truth.y, 1e-3);
  EXPECT_NEAR(dpslam::AngleDifference(odom.theta, truth.theta), 0.0, 1e-3);
}

TEST(Walls, RobotDrivenIntoWallStaysInside) {
  const double width = 4.0, height = 3.0;
  // Straight into a wall, then an arc into a corner, then reversing into the opposite wall.
  const std::vector<Command> commands{{0.8, 0.0, 6.0}, {0.8, 0.6, 6.0}, {-0.8, 0.1, 8.0}};
  for (const double heading : {0.0, 0.7, 2.0, -2.5}) {
    Scenario scenario = CommandScenario(BoxRoomWorld(width, height), {2.0, 1.5, heading}, commands);
    Simulator simulator(scenario, 3);
    const double r = scenario.robot.radius_m;
    double min_x = 1e9, max_x = -1e9;
    while (simulator.Step({})) {
      const Pose2 p = simulator.true_pose();
      min_x = std::min(min_x, p.x);
      max_x = std::max(max_x, p.x);
      ASSERT_GE(p.x, r - 0.02) << "t=" << simulator.time_s();
      ASSERT_LE(p.x, width - r + 0.02) << "t=" << simulator.time_s();
      ASSERT_GE(p.y, r - 0.02) << "t=" << simulator.time_s();
      ASSERT_LE(p.y, height - r + 0.02) << "t=" << simulator.time_s();
    }
    // It did reach a wall (the test would be empty otherwise).
    EXPECT_TRUE(min_x < r + 0.05 || max_x > width - r - 0.05) << "heading " << heading;
  }
}

TEST(Walls, BlockedRouteEndsWithoutCompleting) {
  // The second waypoint lies behind a wall the robot cannot pass.
  Scenario scenario;
  scenario.world = BoxRoomWorld(6.0, 4.0);
  scenario.world.walls.push_back({{{3.0, 0.0}, {3.0, 4.0}}, false});
  Route route;
  route.waypoints = {{1.0, 2.0}, {5.0, 2.0}};
  route.closed = false;
  scenario.route = route;
  Simulator simulator(scenario, 1);
  simulator.Run({});
  EXPECT_FALSE(simulator.route_completed());
  EXPECT_NEAR(simulator.time_s(), 3.0 * ExpectedDuration(scenario) + 60.0, 0.02);
  EXPECT_LT(simulator.true_pose().x, 3.0);

  scenario.world.walls.pop_back();
  Simulator free_run(scenario, 1);
  free_run.Run({});
  EXPECT_TRUE(free_run.route_completed());
  EXPECT_NEAR(free_run.true_pose().x, 5.0, scenario.route->tolerance_m + 0.05);
}

TEST(Walls, StuckTimeoutGivesUpABlockedWaypoint) {
  // As above, with a third waypoint the robot can reach: after 3 s wedged against the wall it
  // gives up (5, 2) and drives to (1, 3).
  Scenario scenario;
  scenario.world = BoxRoomWorld(6.0, 4.0);
  scenario.world.walls.push_back({{{3.0, 0.0}, {3.0, 4.0}}, false});
  Route route;
  route.waypoints = {{1.0, 2.0}, {5.0, 2.0}, {1.0, 3.0}};
  route.closed = false;
  route.stuck_timeout_s = 3.0;
  scenario.route = route;
  Simulator simulator(scenario, 1);
  double stuck_since_s = -1.0;
  double longest_stuck_s = 0.0;
  Pose2 last = simulator.true_pose();
  while (simulator.Step({})) {
    const Pose2 p = simulator.true_pose();
    const bool still = std::hypot(p.x - last.x, p.y - last.y) < 1e-4;
    if (still && stuck_since_s < 0.0) stuck_since_s = simulator.time_s();
    if (!still) stuck_since_s = -1.0;
    if (still) longest_stuck_s = std::max(longest_stuck_s, simulator.time_s() - stuck_since_s);
    last = p;
  }
  EXPECT_TRUE(simulator.route_completed());
  EXPECT_LT(simulator.time_s(), 30.0);
  EXPECT_NEAR(simulator.true_pose().x, 1.0, route.tolerance_m + 0.05);
  EXPECT_NEAR(simulator.true_pose().y, 3.0, route.tolerance_m + 0.05);
  EXPECT_NEAR(longest_stuck_s, 3.0, 0.2);
}

}  // namespace
}  // namespace dpsim
