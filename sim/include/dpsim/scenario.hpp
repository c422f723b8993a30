#pragma once
// A simulation scenario (DESIGN.md section 4): world, robot, sensors and their noise, route or
// commands, rare events, people, seed, SLAM settings and the expected metric bounds.
//
// Scenario file (`scenarios/*.yaml`), all keys optional unless said, unknown keys an error:
//
//   name: loop_5laps
//   world: ../worlds/loop_corridor.yaml   # required, relative to the scenario file
//   seed: 1
//   duration_s: 0                         # 0: until the route or the commands are done
//   physics_step_s: 0.01
//   map_resolution_m: 0.028571            # ground-truth raster (default 1/35 m)
//   start: [x, y, theta_deg]              # default: first waypoint, facing the second
//   robot: {wheel_base_m, wheel_radius_m, radius_m, max_speed_mps, max_accel_mps2,
//           max_turn_rate_radps, max_turn_accel_radps2, laser_offset_m, laser_offset_y_m,
//           laser_offset_param}
//   odometry: {rate_hz, left_radius_error, right_radius_error, wheel_base_error,
//              ticks_per_rev, noise}
//   laser: {beams, fov_deg, max_range_m, rate_hz, range_sigma_m, spurious_rate, dropout_rate}
//   route: {waypoints: [[x, y], ...], laps: 1, closed: true, speed_mps: 0.5, tolerance_m: 0.3,
//           stuck_timeout_s: 0}
//   commands: [{v: 0.5, w: 0.0, duration_s: 2}]   # instead of route
//   events: [{kind: wheel_slip, time_s: 12, wheel: left, duration_s: 0.5, magnitude: 0.5}]
//   event_rates: {wheel_slip_per_m, bump_per_m, encoder_spike_per_m, corrupted_scan_per_m}
//   people: [{path: [[x, y], ...], speed_mps: 1.0, radius_m: 0.25, loop: false,
//             start_time_s: 0}]
//   slam: {...}      # kept as YAML text for the tools (SlamOptions)
//   expect: {...}    # metric name -> bound (see dpeval::IsLowerBound)
//
// Limits (a value outside is an error naming the file, the line of the key, the key and the
// allowed range; see also scenarios/README.md):
//   physics_step_s [0.0001, 0.05] s; map_resolution_m [0.005, 1] m; duration_s [0, 1e5] s;
//   start x, y within the world's bounds and not in an image world's wall, theta_deg
//   [-3600, 3600]; robot: wheel_base_m (0, 10], wheel_radius_m (0, 5], radius_m (0, 10],
//   max_speed_mps (0, 20], max_accel_mps2 (0, 1e6] (1e6: no limit), max_turn_rate_radps
//   (0, 100], max_turn_accel_radps2 (0, 1e6], laser_offset_m [0, radius_m), laser_offset_y_m
//   [-radius_m, radius_m] (the laser's distance from the pivot below radius_m); odometry: rate_hz
//   (0, 200], *_error (-0.5, 0.5), ticks_per_rev [1, 1e7], noise [0, 1]; laser: beams [2, 10000],
//   fov_deg (0, 360], max_range_m (0, 1000], rate_hz (0, 100], range_sigma_m [0, 10],
//   spurious_rate and dropout_rate [0, 1]; route: 2 to 10000 waypoints, laps [1, 10000],
//   speed_mps (0, robot.max_speed_mps], tolerance_m (0, 100], stuck_timeout_s [0, 1e5] s;
//   commands: at most 100000, v [-20, 20] m/s, w [-100, 100] rad/s, duration_s (0, 1e5];
//   events: at most 100000, time_s
//   [0, 1e5], wheel_slip duration_s (0, 3600] and magnitude [0, 1], bump magnitude [0, 10] m,
//   direction_deg and turn_deg [-3600, 3600], encoder_spike magnitude whole ticks within
//   +-1e6, corrupted_scan magnitude [0, 1]; event_rates [0, 100] per metre; people: at most
//   1000, speed_mps (0, 20], radius_m (0, 10], start_time_s [0, 1e5]; expect: finite bounds on
//   metrics that eval produces. The run as a whole: its TimeLimit at most kMaxSimTime_s, at
//   most kMaxPhysicsSteps physics steps, kMaxLoggedReadings laser readings and
//   kMaxOdometryReadings odometry readings, and a ground-truth raster (world.pgm) within the
//   memory budget (kRasterBytesPerPixel per pixel). Path coordinates as world coordinates.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dpsim/world.hpp"

namespace dpsim {

inline constexpr double kMaxSimTime_s = 1e5;
inline constexpr double kMaxPhysicsSteps = 2e7;
inline constexpr double kMaxLoggedReadings = 2e8;
inline constexpr double kMaxOdometryReadings = 2e7;

// The differential-drive robot. The controller and the odometry use these nominal values; the
// true wheels differ by the odometry errors below.
struct RobotOptions {
  double wheel_base_m = 0.5;
  double wheel_radius_m = 0.1;
  double radius_m = 0.3;  // the body is a disc; it covers the laser so rays start outside walls
  double max_speed_mps = 1.0;        // per wheel, at the ground
  double max_accel_mps2 = 1.0;       // of the commanded forward speed
  double max_turn_rate_radps = 1.5;
  double max_turn_accel_radps2 = 4.0;
  double laser_offset_m = 0.25;      // laser ahead of the wheel axis (the pivot)
  double laser_offset_y_m = 0.0;     // laser left of the robot's centre line
  // Whether the log states the mounting in PARAM lines (robot_frontlaser_offset, and
  // robot_frontlaser_side_offset when laser_offset_y_m is not 0). false: only the laser pose
  // of each FLASER / ROBOTLASER1 line tells where the laser sits, as in many published logs.
  bool laser_offset_param = true;
};

// Wheel encoders to odometry (DESIGN.md section 4): the odometry integrates nominal radii and
// wheel base, the true robot rolls on radius * (1 + radius_error) and turns about
// wheel_base * (1 + wheel_base_error).
struct OdometryOptions {
  double rate_hz = 20.0;
  double left_radius_error = 0.0;   // relative, e.g. 0.01 = true wheel 1 % larger
  double right_radius_error = 0.0;
  double wheel_base_error = 0.0;    // relative
  int ticks_per_rev = 4096;         // encoder quantisation
  // Random walk of each wheel's measured travel: standard deviation in metres after 1 m of
  // wheel travel (growing with the square root of the distance).
  double noise = 0.0;
};

// Scans are logged as FLASER when fov_deg is 180 and beams is odd (the FLASER convention of
// beams from -90 to +90 deg), else as ROBOTLASER1, which states its geometry.
struct LaserOptions {
  int beams = 181;
  double fov_deg = 180.0;       // beams spread evenly from -fov/2 to +fov/2
  double max_range_m = 8.0;     // no return and anything beyond reads exactly this
  double rate_hz = 5.0;
  double range_sigma_m = 0.015;
  double spurious_rate = 0.0;   // probability per beam of a short random return
  double dropout_rate = 0.0;    // probability per beam of a missing return (max range)
};

struct Route {
  std::vector<Point2> waypoints;
  int laps = 1;
  bool closed = true;       // a lap returns to the first waypoint; open routes run once
  double speed_mps = 0.5;
  double tolerance_m = 0.3;  // a waypoint counts as reached within this distance
  // A navigator's give-up rule: when the robot has neither moved kStuckDistanceM nor turned
  // kStuckTurnRad for this long (wedged against clutter while its wheels turn), it gives up
  // the waypoint and heads for the next one. 0: never give up (the robot stays stuck until
  // the run is cut off).
  double stuck_timeout_s = 0.0;
};

// One scripted command: forward speed and turn rate held for a time.
struct Command {
  double v_mps = 0.0;
  double w_radps = 0.0;
  double duration_s = 0.0;
};

enum class EventKind { kWheelSlip, kBump, kEncoderSpike, kCorruptedScan };
enum class Wheel { kLeft, kRight };

// A rare event at a given time. Parameters by kind (magnitude is what events.csv reports):
// - wheel_slip: `wheel` loses `magnitude` (0..1) of its traction for `duration_s`; the encoder
//   keeps counting the wheel's turns, the robot moves less.
// - bump: the robot is shifted by `magnitude` metres towards `direction_deg` (robot frame) and
//   turned by `turn_deg`, over 0.1 s; the encoders do not notice.
// - encoder_spike: `wheel`'s encoder jumps by `magnitude` ticks; the robot does not move.
// - corrupted_scan: the next scan has a share `magnitude` (0..1) of its beams replaced by
//   uniform random ranges.
struct EventSpec {
  EventKind kind = EventKind::kWheelSlip;
  double time_s = 0.0;
  Wheel wheel = Wheel::kLeft;
  double duration_s = 0.5;
  double magnitude = 0.5;
  double direction_deg = 90.0;
  double turn_deg = 5.0;
};

// Seeded random rates per metre of travel. A random event takes its kind's default parameters
// (EventSpec defaults; spikes 200 ticks, bumps 0.1 m) with the magnitude scaled by a uniform
// factor in [0.5, 1.5) and a random wheel and direction.
struct EventRates {
  double wheel_slip_per_m = 0.0;
  double bump_per_m = 0.0;
  double encoder_spike_per_m = 0.0;
  double corrupted_scan_per_m = 0.0;
};

// A person-sized body walking a path: the laser sees it, the ground-truth map does not. People
// pass through walls and through the robot (no collisions), and walk at constant speed.
struct PersonSpec {
  std::vector<Point2> path;  // at least 2 points
  double speed_mps = 1.0;
  double radius_m = 0.25;
  bool loop = false;  // true: back to the first point; false: back and forth
  double start_time_s = 0.0;
};

struct Scenario {
  std::string name;
  std::filesystem::path source;      // the scenario file (empty when built in code)
  std::filesystem::path world_path;  // resolved world file (empty when built in code)
  World world;
  std::uint64_t seed = 1;
  double duration_s = 0.0;  // 0: until the route or commands end
  double physics_step_s = 0.01;
  double map_resolution_m = 1.0 / 35.0;
  std::optional<Pose2> start;  // world pose; see StartPose
  RobotOptions robot;
  OdometryOptions odometry;
  LaserOptions laser;
  std::optional<Route> route;
  std::vector<Command> commands;
  std::vector<EventSpec> events;
  EventRates event_rates;
  std::vector<PersonSpec> people;
  std::string slam_config_yaml;  // the `slam:` block as YAML text ("" when absent)
  // Bounds on evaluation metrics, metric name -> bound. A name ending in `_min`, or one of
  // map_f1, map_precision, map_recall, is a lower bound (the metric must be >= the bound); every
  // other name is an upper bound (the metric must be <= the bound). See dpeval::IsLowerBound.
  std::map<std::string, double> expect;
};

// How to load a scenario.
struct ScenarioLoadOptions {
  // The metric names an `expect:` bound may name (with or without a `_min` / `_max` suffix);
  // empty: not checked.
  std::vector<std::string> known_metrics;
  // For the world's image and the ground-truth raster (see the limits above).
  std::uint64_t max_memory_bytes = dpslam::kDefaultMaxMemoryBytes;
};

// Loads and validates a scenario and its world. Throws dpslam::InputError naming the file, line
// and key (for example "s.yaml:7: laser.beams: 1 is outside the allowed range [2, 10000]").
Scenario LoadScenario(const std::filesystem::path& path, const ScenarioLoadOptions& options = {});

// Parses scenario YAML text as if it were the file `path` (a relative `world:` resolves against
// the folder of `path`, errors name `path`), with the same checks as LoadScenario, which parses
// the file's content.
Scenario ParseScenario(const std::string& yaml_text, const std::filesystem::path& path,
                       const ScenarioLoadOptions& options = {});

// Checks a scenario against the limits above; throws InputError naming the field (dotted, with
// list indexes: "events[2].magnitude").
void ValidateScenario(const Scenario& scenario,
                      std::uint64_t max_memory_bytes = dpslam::kDefaultMaxMemoryBytes);

// The robot's start pose: `start`, else the first waypoint facing the second, else the origin.
Pose2 StartPose(const Scenario& scenario);

// The resolved scenario as YAML (every value explicit, `seed`, the world as an absolute path;
// empty for a world built in code, which then does not load back).
std::string ScenarioToYaml(const Scenario& scenario, std::uint64_t seed);

// The simulated time the scenario should take in seconds: duration_s if set, else the command
// durations, else an estimate from the route length and speed (for progress displays).
double ExpectedDuration(const Scenario& scenario);

// When the simulator stops at the latest, seconds: duration_s if set, else the commands' total,
// else, for a route, 3 x ExpectedDuration + 60 s (a robot that cannot reach a waypoint must not
// run forever).
double TimeLimit(const Scenario& scenario);

// Where the straight legs of the scenario's route pass through the world: one message for each
// leg that does, naming the leg, the first obstacle it enters (a wall, a closed door, a box, a
// circle or an occupied pixel of the image) and the point, for example "route leg 10 -> 1 (the
// lap's closing leg), from (26, 16.25) to (2, 2), enters a box at (24.91, 15.39)". The legs are
// the ones the controller drives: to the first waypoint when the start is elsewhere, waypoint to
// waypoint, and back to the first when the route is closed. The robot's radius is not counted:
// grazing is not reported, only a centre line through an obstacle. Empty without a route. When
// checking every leg against every obstacle would take too long (a bound on their product), one
// message says that the route was not checked.
// (A warning, not an error: a scenario may mean the robot to run into what it did not plan for.)
std::vector<std::string> RouteObstructions(const Scenario& scenario);

const char* EventKindName(EventKind kind);

}  // namespace dpsim
