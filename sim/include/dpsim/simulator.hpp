#pragma once
// The simulation itself (DESIGN.md section 4): a dynamic Box2D disc driven by differential-drive
// wheel speeds at a fixed physics step, wheel encoders integrated to odometry, a ray-cast laser,
// rare events and walking people. Box2D stays inside the implementation.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dpsim/scenario.hpp"
#include "dpslam/sensor_data.hpp"

namespace dpsim {

// One injected rare event, as written to events.csv. Besides the four event kinds of
// EventKind, a walking person entering the world is logged as kind "person" (magnitude: its
// speed in m/s; detail: id, radius and first path point), and every episode of the robot
// touching the world (a wall, box or circle, within Box2D's 1 cm contact skin; touches less
// than 0.2 s apart are one episode) as kind "contact": time_s its start, magnitude its
// duration in seconds, detail `duration_s`, the first contact point `x` `y` (world metres),
// the true and the odometry path length during the contact (`truth_path_m`,
// `odometry_path_m`: a wedged robot whose wheels keep turning has a long odometry path and a
// short true one) and `truth_shift_m`, how far the true pose moved from start to end. A
// contact is reported (on_event) when it ends, or when the run ends.
struct SimEvent {
  double time_s = 0.0;
  std::string kind;        // wheel_slip, bump, encoder_spike, corrupted_scan, person, contact
  double magnitude = 0.0;  // slip share, bump metres, spike ticks, corrupted share, person m/s,
                           // contact seconds
  std::string detail;  // "key=value" pairs separated by spaces, no commas
  bool random = false;  // drawn from event_rates rather than scheduled
};

// Where the simulator's output goes; any callback may be empty.
struct SimulationSink {
  std::function<void(const dpslam::OdometryReading&)> on_odometry;
  // A scan and the true pose at the same time.
  std::function<void(const dpslam::LaserScan&, const dpslam::TruePoseReading&)> on_scan;
  std::function<void(const SimEvent&)> on_event;
};

class Simulator {
 public:
  // Builds the world and robot. `seed` drives every random stream. Throws InputError for an
  // invalid scenario.
  Simulator(const Scenario& scenario, std::uint64_t seed);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // The PARAM lines that open the log (laser max range and offset, robot geometry).
  std::vector<dpslam::ParamRecord> Params() const;

  // Advances one physics step and reports what became due. Returns false once the scenario is
  // over (route or commands done, or duration reached); then Step does nothing.
  bool Step(const SimulationSink& sink);

  // Runs to the end.
  void Run(const SimulationSink& sink);

  bool done() const;
  double time_s() const;              // simulated seconds since start
  dpslam::Pose2 true_pose() const;    // world_T_robot (the body pose)
  dpslam::Pose2 odometry_pose() const;  // odom_T_robot integrated from the encoders
  double distance_m() const;          // true path length travelled so far
  // True when there is no route or every waypoint of every lap has been reached. Without a
  // duration_s, a route run stops at three times ExpectedDuration plus 60 s even if the robot
  // is stuck; then this is false.
  bool route_completed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dpsim
