// Each rare event kind is applied and logged; people appear in the scans (DESIGN.md section 4).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "dpsim/scenes.hpp"
#include "dpsim/simulator.hpp"

namespace dpsim {
namespace {

struct RunResult {
  Pose2 truth;
  Pose2 odometry;
  std::vector<SimEvent> events;
  std::vector<dpslam::LaserScan> scans;
};

RunResult Simulate(const Scenario& scenario, std::uint64_t seed = 1) {
  RunResult run;
  Simulator simulator(scenario, seed);
  SimulationSink sink;
  sink.on_event = [&](const SimEvent& e) { run.events.push_back(e); };
  sink.on_scan = [&](const dpslam::LaserScan& s, const dpslam::TruePoseReading&) { run.scans.push_back(s); };
  simulator.Run(sink);
  run.truth = simulator.true_pose();
  run.odometry = simulator.odometry_pose();
  return run;
}

Scenario Straight() {
  Scenario scenario = CommandScenario(BoxRoomWorld(30.0, 20.0), {2.0, 10.0, 0.0}, {{0.5, 0.0, 10.0}});
  scenario.odometry.ticks_per_rev = 4096;
  return scenario;
}

EventSpec Event(EventKind kind, double time_s, double magnitude) {
  EventSpec e;
  e.kind = kind;
  e.time_s = time_s;
  e.magnitude = magnitude;
  return e;
}

TEST(Events, WheelSlipMovesTheRobotNotTheEncoders) {
  const RunResult base = Simulate(Straight());
  Scenario scenario = Straight();
  EventSpec slip = Event(EventKind::kWheelSlip, 2.0, 0.5);
  slip.wheel = Wheel::kLeft;
  slip.duration_s = 1.0;
  scenario.events.push_back(slip);
  const RunResult run = Simulate(scenario);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].kind, "wheel_slip");
  EXPECT_NEAR(run.events[0].time_s, 2.0, 1e-9);
  EXPECT_EQ(run.events[0].magnitude, 0.5);
  EXPECT_EQ(run.events[0].detail, "wheel=left duration_s=1");
  // Half the left wheel's traction for 1 s: the robot turns left by (0.5 - 0.25) / 0.5 rad.
  EXPECT_NEAR(run.truth.theta - base.truth.theta, 0.5, 0.01);
  EXPECT_NEAR(run.odometry.x, base.odometry.x, 1e-9);
  EXPECT_NEAR(run.odometry.theta, base.odometry.theta, 1e-9);
}

TEST(Events, BumpShiftsAndTurnsTheRobot) {
  const RunResult base = Simulate(Straight());
  Scenario scenario = Straight();
  EventSpec bump = Event(EventKind::kBump, 3.0, 0.2);
  bump.direction_deg = 90.0;
  bump.turn_deg = 10.0;
  scenario.events.push_back(bump);
  const RunResult run = Simulate(scenario);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].kind, "bump");
  EXPECT_NEAR(run.truth.theta - base.truth.theta, 10.0 * std::numbers::pi / 180.0, 2e-3);
  // 0.2 m sideways, and then 7 s at 0.5 m/s on a heading turned by 10 degrees.
  const double expected_dy = 0.2 + 3.5 * std::sin(10.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(run.truth.y - base.truth.y, expected_dy, 0.03);
  EXPECT_NEAR(run.odometry.y, base.odometry.y, 1e-9);
}

TEST(Events, EncoderSpikeMovesOnlyTheOdometry) {
  const RunResult base = Simulate(Straight());
  Scenario scenario = Straight();
  EventSpec spike = Event(EventKind::kEncoderSpike, 4.0, 1000.0);
  spike.wheel = Wheel::kRight;
  scenario.events.push_back(spike);
  const RunResult run = Simulate(scenario);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].kind, "encoder_spike");
  EXPECT_EQ(run.events[0].magnitude, 1000.0);
  const double spike_m = 1000.0 * 2.0 * std::numbers::pi * 0.1 / 4096.0;
  EXPECT_NEAR(run.odometry.theta - base.odometry.theta, spike_m / 0.5, 1e-6);
  EXPECT_NEAR(run.truth.x, base.truth.x, 1e-6);
  EXPECT_NEAR(run.truth.y, base.truth.y, 1e-6);
}

TEST(Events, CorruptedScanChangesOneScan) {
  const RunResult base = Simulate(Straight());
  Scenario scenario = Straight();
  scenario.events.push_back(Event(EventKind::kCorruptedScan, 2.0, 0.8));
  const RunResult run = Simulate(scenario);
  ASSERT_EQ(run.events.size(), 1u);
  EXPECT_EQ(run.events[0].kind, "corrupted_scan");
  ASSERT_EQ(run.scans.size(), base.scans.size());
  for (std::size_t k = 0; k < run.scans.size(); ++k) {
    std::size_t differing = 0;
    for (std::size_t i = 0; i < run.scans[k].size(); ++i) {
      differing += run.scans[k].ranges_m[i] != base.scans[k].ranges_m[i] ? 1 : 0;
    }
    if (k == 10) {  // the scan at t = 2 s
      EXPECT_NEAR(static_cast<double>(differing) / 181.0, 0.8, 0.1);
    } else {
      EXPECT_EQ(differing, 0u) << "scan " << k;
    }
  }
}

TEST(Events, RandomRatesPerMetre) {
  Scenario scenario = Straight();
  scenario.commands = {{0.5, 0.0, 40.0}};  // 20 m
  scenario.world = BoxRoomWorld(40.0, 20.0);
  scenario.event_rates.encoder_spike_per_m = 0.5;
  scenario.event_rates.corrupted_scan_per_m = 0.5;
  scenario.event_rates.wheel_slip_per_m = 0.25;
  scenario.event_rates.bump_per_m = 0.25;
  const RunResult run = Simulate(scenario, 9);
  std::map<std::string, int> counts;
  for (const SimEvent& e : run.events) {
    EXPECT_TRUE(e.random);
    ++counts[e.kind];
  }
  // Expected 10, 10, 5 and 5 events; Poisson bounds far out in the tails.
  EXPECT_GE(counts["encoder_spike"], 2);
  EXPECT_LE(counts["encoder_spike"], 22);
  EXPECT_GE(counts["corrupted_scan"], 2);
  EXPECT_GE(counts["wheel_slip"], 1);
  EXPECT_GE(counts["bump"], 1);
  // The same seed gives the same events, another seed others.
  const RunResult again = Simulate(scenario, 9);
  ASSERT_EQ(again.events.size(), run.events.size());
  for (std::size_t i = 0; i < run.events.size(); ++i) EXPECT_EQ(again.events[i].time_s, run.events[i].time_s);
  const RunResult other = Simulate(scenario, 10);
  bool differs = other.events.size() != run.events.size();
  for (std::size_t i = 0; !differs && i < run.events.size(); ++i) differs = other.events[i].time_s != run.events[i].time_s;
  EXPECT_TRUE(differs);
}

TEST(People, WalkingPersonAppearsInScans) {
  // The robot stands in a 10 m x 4 m room facing the far wall; a person crosses in front.
  Scenario scenario = CommandScenario(BoxRoomWorld(10.0, 4.0), {1.0, 2.0, 0.0}, {{0.0, 0.0, 8.0}});
  PersonSpec person;
  person.path = {{5.0, 0.5}, {5.0, 3.5}};
  person.speed_mps = 1.0;
  person.radius_m = 0.25;
  scenario.people.push_back(person);
  const RunResult run = Simulate(scenario);
  ASSERT_EQ(run.events.size(), 1u);  // the person's appearance is logged
  EXPECT_EQ(run.events[0].kind, "person");
  EXPECT_EQ(run.events[0].time_s, 0.0);
  const double wall = 10.0 - 1.25;
  std::size_t seen = 0;
  for (const auto& scan : run.scans) {
    if (scan.ranges_m[90] < wall - 3.0) {
      EXPECT_NEAR(scan.ranges_m[90], 5.0 - 1.25 - 0.25, 0.3);
      ++seen;
    }
  }
  // Back and forth over 3 m at 1 m/s: in front of the central beam twice in 8 s.
  EXPECT_GE(seen, 2u);
  EXPECT_LT(seen, run.scans.size());
}

TEST(People, PassThroughTheRobotWithoutPushingIt) {
  Scenario scenario = CommandScenario(BoxRoomWorld(10.0, 4.0), {5.0, 2.0, 0.0}, {{0.0, 0.0, 6.0}});
  PersonSpec person;
  person.path = {{5.0, 0.4}, {5.0, 3.6}};  // straight through the standing robot
  scenario.people.push_back(person);
  Simulator simulator(scenario, 1);
  simulator.Run({});
  EXPECT_NEAR(simulator.true_pose().x, 5.0, 1e-6);
  EXPECT_NEAR(simulator.true_pose().y, 2.0, 1e-6);
}

// The value of `key=` in an event's detail.
double DetailValue(const SimEvent& event, const std::string& key) {
  const std::string token = key + "=";
  const std::size_t at = (" " + event.detail).find(" " + token);
  if (at == std::string::npos) return std::nan("");
  return std::stod(event.detail.substr(at + token.size()));
}

std::vector<SimEvent> Contacts(const RunResult& run) {
  std::vector<SimEvent> contacts;
  for (const SimEvent& e : run.events) {
    if (e.kind == "contact") contacts.push_back(e);
  }
  return contacts;
}

TEST(Contacts, WedgedAgainstAWallWhileTheWheelsTurn) {
  // From x = 2 at 0.5 m/s toward the wall at x = 4: the disc (radius 0.3) touches it after
  // 1.7 m (3.4 s) and pushes for the remaining 2.6 s; the encoders count on.
  Scenario scenario = CommandScenario(BoxRoomWorld(4.0, 4.0), {2.0, 2.0, 0.0}, {{0.5, 0.0, 6.0}});
  const RunResult run = Simulate(scenario);
  const std::vector<SimEvent> contacts = Contacts(run);
  ASSERT_EQ(contacts.size(), 1u);
  const SimEvent& c = contacts[0];
  EXPECT_NEAR(c.time_s, 3.4, 0.05);
  EXPECT_NEAR(c.magnitude, 2.6, 0.05);
  EXPECT_DOUBLE_EQ(DetailValue(c, "duration_s"), c.magnitude);
  EXPECT_NEAR(DetailValue(c, "x"), 4.0, 0.02);
  EXPECT_NEAR(DetailValue(c, "y"), 2.0, 0.02);
  EXPECT_LT(DetailValue(c, "truth_path_m"), 0.03);
  EXPECT_LT(DetailValue(c, "truth_shift_m"), 0.03);
  EXPECT_NEAR(DetailValue(c, "odometry_path_m"), 1.3, 0.05);
  EXPECT_NEAR(run.truth.x, 3.7, 0.02);
  EXPECT_NEAR(run.odometry.x, 5.0, 0.02);
}

TEST(Contacts, NoneInFreeSpace) { EXPECT_TRUE(Contacts(Simulate(Straight())).empty()); }

TEST(Contacts, TwoTouchesAreTwoEpisodesInTimeOrder) {
  // Into the wall, back off for 1 s, into it again.
  Scenario scenario = CommandScenario(BoxRoomWorld(4.0, 4.0), {3.0, 2.0, 0.0},
                                      {{0.5, 0.0, 2.0}, {-0.5, 0.0, 1.0}, {0.5, 0.0, 2.0}});
  const std::vector<SimEvent> contacts = Contacts(Simulate(scenario));
  ASSERT_EQ(contacts.size(), 2u);
  EXPECT_NEAR(contacts[0].time_s, 1.4, 0.05);
  EXPECT_NEAR(contacts[0].magnitude, 0.6, 0.05);
  EXPECT_NEAR(contacts[1].time_s, 4.0, 0.05);
  EXPECT_NEAR(contacts[1].magnitude, 1.0, 0.05);
}

}  // namespace
}  // namespace dpsim
