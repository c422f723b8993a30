#include "dpsim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dpslam/error.hpp"
#include "yaml_reader.hpp"

namespace dpsim {
namespace {

using internal::MapReader;

constexpr double kDegToRad = std::numbers::pi / 180.0;

RobotOptions ReadRobot(const MapReader& r) {
  r.AllowOnly({"wheel_base_m", "wheel_radius_m", "radius_m", "max_speed_mps", "max_accel_mps2",
               "max_turn_rate_radps", "max_turn_accel_radps2", "laser_offset_m"});
  RobotOptions o;
  o.wheel_base_m = r.PositiveDouble("wheel_base_m", o.wheel_base_m);
  o.wheel_radius_m = r.PositiveDouble("wheel_radius_m", o.wheel_radius_m);
  o.radius_m = r.PositiveDouble("radius_m", o.radius_m);
  o.max_speed_mps = r.PositiveDouble("max_speed_mps", o.max_speed_mps);
  o.max_accel_mps2 = r.PositiveDouble("max_accel_mps2", o.max_accel_mps2);
  o.max_turn_rate_radps = r.PositiveDouble("max_turn_rate_radps", o.max_turn_rate_radps);
  o.max_turn_accel_radps2 = r.PositiveDouble("max_turn_accel_radps2", o.max_turn_accel_radps2);
  o.laser_offset_m = r.Double("laser_offset_m", o.laser_offset_m);
  return o;
}

OdometryOptions ReadOdometry(const MapReader& r) {
  r.AllowOnly({"rate_hz", "left_radius_error", "right_radius_error", "wheel_base_error",
               "ticks_per_rev", "noise"});
  OdometryOptions o;
  o.rate_hz = r.PositiveDouble("rate_hz", o.rate_hz);
  o.left_radius_error = r.Double("left_radius_error", o.left_radius_error);
  o.right_radius_error = r.Double("right_radius_error", o.right_radius_error);
  o.wheel_base_error = r.Double("wheel_base_error", o.wheel_base_error);
  o.ticks_per_rev = r.Int("ticks_per_rev", o.ticks_per_rev);
  o.noise = r.NonNegativeDouble("noise", o.noise);
  return o;
}

LaserOptions ReadLaser(const MapReader& r) {
  r.AllowOnly({"beams", "fov_deg", "max_range_m", "rate_hz", "range_sigma_m", "spurious_rate",
               "dropout_rate"});
  LaserOptions o;
  o.beams = r.Int("beams", o.beams);
  o.fov_deg = r.PositiveDouble("fov_deg", o.fov_deg);
  o.max_range_m = r.PositiveDouble("max_range_m", o.max_range_m);
  o.rate_hz = r.PositiveDouble("rate_hz", o.rate_hz);
  o.range_sigma_m = r.NonNegativeDouble("range_sigma_m", o.range_sigma_m);
  o.spurious_rate = r.Probability("spurious_rate", o.spurious_rate);
  o.dropout_rate = r.Probability("dropout_rate", o.dropout_rate);
  return o;
}

Wheel ReadWheel(const MapReader& r) {
  const std::string wheel = r.String("wheel", "left");
  if (wheel == "left") return Wheel::kLeft;
  if (wheel == "right") return Wheel::kRight;
  r.Fail("wheel", "must be 'left' or 'right', not '" + wheel + "'");
}

EventSpec ReadEvent(const MapReader& r) {
  EventSpec e;
  const std::string kind = r.String("kind", "");
  if (kind.empty()) r.Fail("kind", "is required");
  if (!r.Has("time_s")) r.Fail("time_s", "is required");
  e.time_s = r.NonNegativeDouble("time_s", 0.0);
  if (kind == "wheel_slip") {
    r.AllowOnly({"kind", "time_s", "wheel", "duration_s", "magnitude"});
    e.kind = EventKind::kWheelSlip;
    e.wheel = ReadWheel(r);
    e.duration_s = r.PositiveDouble("duration_s", 0.5);
    e.magnitude = r.Probability("magnitude", 0.5);
  } else if (kind == "bump") {
    r.AllowOnly({"kind", "time_s", "magnitude", "direction_deg", "turn_deg"});
    e.kind = EventKind::kBump;
    e.magnitude = r.NonNegativeDouble("magnitude", 0.1);
    e.direction_deg = r.Double("direction_deg", 90.0);
    e.turn_deg = r.Double("turn_deg", 5.0);
  } else if (kind == "encoder_spike") {
    r.AllowOnly({"kind", "time_s", "wheel", "magnitude"});
    e.kind = EventKind::kEncoderSpike;
    e.wheel = ReadWheel(r);
    e.magnitude = r.Double("magnitude", 200.0);
    if (e.magnitude != std::round(e.magnitude)) r.Fail("magnitude", "must be a whole number of ticks");
  } else if (kind == "corrupted_scan") {
    r.AllowOnly({"kind", "time_s", "magnitude"});
    e.kind = EventKind::kCorruptedScan;
    e.magnitude = r.Probability("magnitude", 0.5);
  } else {
    r.Fail("kind", "unknown event kind '" + kind +
                       "' (known: wheel_slip, bump, encoder_spike, corrupted_scan)");
  }
  return e;
}

std::string NodeToYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

void EmitPoints(YAML::Emitter& out, const std::vector<Point2>& points) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Point2 p : points) out << YAML::Flow << YAML::BeginSeq << p.x << p.y << YAML::EndSeq;
  out << YAML::EndSeq;
}

[[noreturn]] void Invalid(const Scenario& s, const std::string& field, const std::string& message) {
  throw dpslam::InputError(s.source.string(), 0, field, message);
}

double SegmentDistance(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length_sq = dx * dx + dy * dy;
  const double t = length_sq > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length_sq, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// What the robot's disc at the start pose overlaps, or "" when it is free.
std::string StartObstruction(const Scenario& s) {
  const Pose2 start = StartPose(s);
  const Point2 p{start.x, start.y};
  const double r = s.robot.radius_m;
  for (const Segment& seg : WallSegments(s.world)) {
    if (SegmentDistance(p, seg.a, seg.b) < r) return "a wall";
  }
  for (const CircleObstacle& c : s.world.circles) {
    if (std::hypot(p.x - c.center.x, p.y - c.center.y) < r + c.radius_m) return "a circle";
  }
  for (const BoxObstacle& box : s.world.boxes) {
    const Pose2 local = Pose2{box.center.x, box.center.y, box.angle_rad}.Inverse() * Pose2{p.x, p.y, 0.0};
    const double dx = std::max(std::abs(local.x) - box.width_m / 2.0, 0.0);
    const double dy = std::max(std::abs(local.y) - box.height_m / 2.0, 0.0);
    if (std::hypot(dx, dy) < r) return "a box";
  }
  return "";
}

double RouteLength(const Route& route) {
  double lap = 0.0;
  const auto& w = route.waypoints;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) lap += std::hypot(w[i + 1].x - w[i].x, w[i + 1].y - w[i].y);
  if (!route.closed) return lap;
  if (w.size() >= 2) lap += std::hypot(w.front().x - w.back().x, w.front().y - w.back().y);
  return lap * route.laps;
}

}  // namespace

const char* EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kWheelSlip: return "wheel_slip";
    case EventKind::kBump: return "bump";
    case EventKind::kEncoderSpike: return "encoder_spike";
    case EventKind::kCorruptedScan: return "corrupted_scan";
  }
  return "unknown";
}

void ValidateScenario(const Scenario& s) {
  if (!(s.physics_step_s > 0.0 && s.physics_step_s <= 0.05)) {
    Invalid(s, "physics_step_s", "must be in (0, 0.05] seconds");
  }
  if (!(s.map_resolution_m > 0.0)) Invalid(s, "map_resolution_m", "must be greater than 0");
  if (s.duration_s < 0.0) Invalid(s, "duration_s", "must not be negative");
  if (s.robot.laser_offset_m >= s.robot.radius_m) {
    // A laser outside the body could poke into a wall, and a ray that starts inside a Box2D
    // shape does not see that shape.
    Invalid(s, "robot.laser_offset_m", "must be less than robot.radius_m (the laser sits on the body)");
  }
  if (s.robot.laser_offset_m < 0.0) Invalid(s, "robot.laser_offset_m", "must not be negative");
  if (s.odometry.ticks_per_rev < 1) Invalid(s, "odometry.ticks_per_rev", "must be at least 1");
  for (const auto& [field, value] : {std::pair{"odometry.left_radius_error", s.odometry.left_radius_error},
                                     std::pair{"odometry.right_radius_error", s.odometry.right_radius_error},
                                     std::pair{"odometry.wheel_base_error", s.odometry.wheel_base_error}}) {
    if (!(value > -0.5 && value < 0.5)) Invalid(s, field, "must be in (-0.5, 0.5)");
  }
  if (s.laser.beams < 2) Invalid(s, "laser.beams", "must be at least 2");
  if (s.laser.fov_deg > 360.0) Invalid(s, "laser.fov_deg", "must be at most 360");
  const bool has_route = s.route.has_value();
  if (has_route == !s.commands.empty() && has_route) {
    Invalid(s, "commands", "give either route or commands, not both");
  }
  if (!has_route && s.commands.empty() && s.duration_s <= 0.0) {
    Invalid(s, "route", "needs a route, commands, or a duration_s to stand still");
  }
  if (has_route) {
    if (s.route->waypoints.size() < 2) Invalid(s, "route.waypoints", "needs at least 2 points");
    if (s.route->laps < 1) Invalid(s, "route.laps", "must be at least 1");
    if (!(s.route->speed_mps > 0.0)) Invalid(s, "route.speed_mps", "must be greater than 0");
    if (s.route->speed_mps > s.robot.max_speed_mps) {
      Invalid(s, "route.speed_mps", "must not exceed robot.max_speed_mps");
    }
  }
  for (const Command& c : s.commands) {
    if (!(c.duration_s > 0.0)) Invalid(s, "commands.duration_s", "must be greater than 0");
  }
  for (const PersonSpec& p : s.people) {
    if (p.path.size() < 2) Invalid(s, "people.path", "needs at least 2 points");
    if (!(p.speed_mps > 0.0)) Invalid(s, "people.speed_mps", "must be greater than 0");
  }
  if (const std::string what = StartObstruction(s); !what.empty()) {
    const Pose2 start = StartPose(s);
    Invalid(s, s.start || !s.route ? "start" : "route.waypoints",
            "the robot (radius " + std::to_string(s.robot.radius_m).substr(0, 4) + " m) at (" +
                std::to_string(start.x) + ", " + std::to_string(start.y) + ") overlaps " + what);
  }
}

namespace {

Scenario ReadScenario(const YAML::Node& root, const std::filesystem::path& path) {
  const std::string file = path.string();
  const MapReader top(file, root, "");
  top.AllowOnly({"name", "world", "seed", "duration_s", "physics_step_s", "map_resolution_m",
                 "start", "robot", "odometry", "laser", "route", "commands", "events",
                 "event_rates", "people", "slam", "expect"});
  Scenario s;
  s.source = path;
  s.name = top.String("name", path.stem().string());
  const std::string world = top.String("world", "");
  if (world.empty()) top.Fail("world", "is required (a world file relative to the scenario)");
  s.world_path = std::filesystem::path(world).is_absolute() ? std::filesystem::path(world)
                                                             : path.parent_path() / world;
  s.world_path = s.world_path.lexically_normal();
  if (!std::filesystem::is_regular_file(s.world_path)) {
    top.Fail("world", "world file '" + s.world_path.string() + "' does not exist");
  }
  if (top.Has("seed")) {
    try {
      s.seed = top.Raw("seed").as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      top.Fail("seed", "must be a non-negative integer");
    }
  }
  s.duration_s = top.NonNegativeDouble("duration_s", 0.0);
  s.physics_step_s = top.PositiveDouble("physics_step_s", s.physics_step_s);
  s.map_resolution_m = top.PositiveDouble("map_resolution_m", s.map_resolution_m);
  if (top.Has("start")) {
    const std::vector<double> start = top.Doubles("start");
    if (start.size() != 3) top.Fail("start", "must be [x, y, theta_deg]");
    s.start = Pose2{start[0], start[1], dpslam::WrapAngle(start[2] * kDegToRad)};
  }
  if (top.Has("robot")) s.robot = ReadRobot(top.Map("robot"));
  if (top.Has("odometry")) s.odometry = ReadOdometry(top.Map("odometry"));
  if (top.Has("laser")) s.laser = ReadLaser(top.Map("laser"));
  if (top.Has("route") && top.Has("commands")) top.Fail("commands", "give either route or commands, not both");
  if (top.Has("route")) {
    const MapReader r = top.Map("route");
    r.AllowOnly({"waypoints", "laps", "closed", "speed_mps", "tolerance_m"});
    Route route;
    route.waypoints = r.Points("waypoints", 2);
    route.laps = r.Int("laps", 1);
    if (route.laps < 1) r.Fail("laps", "must be at least 1");
    route.closed = r.Bool("closed", true);
    route.speed_mps = r.PositiveDouble("speed_mps", route.speed_mps);
    route.tolerance_m = r.PositiveDouble("tolerance_m", route.tolerance_m);
    s.route = route;
  }
  for (const MapReader& c : top.MapList("commands")) {
    c.AllowOnly({"v", "w", "duration_s"});
    if (!c.Has("duration_s")) c.Fail("duration_s", "is required");
    s.commands.push_back({c.Double("v", 0.0), c.Double("w", 0.0), c.PositiveDouble("duration_s", 1.0)});
  }
  for (const MapReader& e : top.MapList("events")) s.events.push_back(ReadEvent(e));
  if (top.Has("event_rates")) {
    const MapReader r = top.Map("event_rates");
    r.AllowOnly({"wheel_slip_per_m", "bump_per_m", "encoder_spike_per_m", "corrupted_scan_per_m"});
    s.event_rates.wheel_slip_per_m = r.NonNegativeDouble("wheel_slip_per_m", 0.0);
    s.event_rates.bump_per_m = r.NonNegativeDouble("bump_per_m", 0.0);
    s.event_rates.encoder_spike_per_m = r.NonNegativeDouble("encoder_spike_per_m", 0.0);
    s.event_rates.corrupted_scan_per_m = r.NonNegativeDouble("corrupted_scan_per_m", 0.0);
  }
  for (const MapReader& p : top.MapList("people")) {
    p.AllowOnly({"path", "speed_mps", "radius_m", "loop", "start_time_s"});
    PersonSpec person;
    person.path = p.Points("path", 2);
    person.speed_mps = p.PositiveDouble("speed_mps", person.speed_mps);
    person.radius_m = p.PositiveDouble("radius_m", person.radius_m);
    person.loop = p.Bool("loop", false);
    person.start_time_s = p.NonNegativeDouble("start_time_s", 0.0);
    s.people.push_back(std::move(person));
  }
  if (top.Has("slam")) {
    const YAML::Node slam = top.Raw("slam");
    if (!slam.IsMap()) top.Fail("slam", "must be a map of SLAM settings");
    s.slam_config_yaml = NodeToYaml(slam) + "\n";
  }
  if (top.Has("expect")) {
    const MapReader e = top.Map("expect");
    for (const auto& entry : e.node()) {
      const std::string key = entry.first.as<std::string>();
      s.expect[key] = e.Double(key, 0.0);
    }
  }
  s.world = LoadWorld(s.world_path);
  // Field-level checks that need several keys or the world, reported with the key's line.
  try {
    ValidateScenario(s);
  } catch (const dpslam::InputError& error) {
    const std::string field = error.field();
    const std::string top_key = field.substr(0, field.find('.'));
    throw dpslam::InputError(file, top.Line(top_key), field, error.message());
  }
  return s;
}

}  // namespace

Scenario LoadScenario(const std::filesystem::path& path) {
  return ReadScenario(internal::LoadYamlFile(path.string()), path);
}

Scenario ParseScenario(const std::string& yaml_text, const std::filesystem::path& path) {
  return ReadScenario(internal::LoadYamlText(yaml_text, path.string()), path);
}

Pose2 StartPose(const Scenario& s) {
  if (s.start) return *s.start;
  if (s.route && s.route->waypoints.size() >= 2) {
    const Point2 a = s.route->waypoints[0];
    const Point2 b = s.route->waypoints[1];
    return {a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)};
  }
  return {};
}

double ExpectedDuration(const Scenario& s) {
  if (s.duration_s > 0.0) return s.duration_s;
  if (!s.commands.empty()) {
    double total = 0.0;
    for (const Command& c : s.commands) total += c.duration_s;
    return total;
  }
  if (s.route) {
    const std::size_t turns = s.route->waypoints.size() * static_cast<std::size_t>(s.route->laps);
    return RouteLength(*s.route) / s.route->speed_mps + 2.0 * static_cast<double>(turns);
  }
  return 0.0;
}

std::string ScenarioToYaml(const Scenario& s, std::uint64_t seed) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << s.name;
  out << YAML::Key << "world" << YAML::Value
      << (s.world_path.empty() ? std::string() : std::filesystem::absolute(s.world_path).string());
  out << YAML::Key << "seed" << YAML::Value << seed;
  out << YAML::Key << "duration_s" << YAML::Value << s.duration_s;
  out << YAML::Key << "physics_step_s" << YAML::Value << s.physics_step_s;
  out << YAML::Key << "map_resolution_m" << YAML::Value << s.map_resolution_m;
  const Pose2 start = StartPose(s);
  out << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginSeq << start.x << start.y
      << start.theta / kDegToRad << YAML::EndSeq;
  const RobotOptions& r = s.robot;
  out << YAML::Key << "robot" << YAML::Value << YAML::BeginMap
      << YAML::Key << "wheel_base_m" << YAML::Value << r.wheel_base_m
      << YAML::Key << "wheel_radius_m" << YAML::Value << r.wheel_radius_m
      << YAML::Key << "radius_m" << YAML::Value << r.radius_m
      << YAML::Key << "max_speed_mps" << YAML::Value << r.max_speed_mps
      << YAML::Key << "max_accel_mps2" << YAML::Value << r.max_accel_mps2
      << YAML::Key << "max_turn_rate_radps" << YAML::Value << r.max_turn_rate_radps
      << YAML::Key << "max_turn_accel_radps2" << YAML::Value << r.max_turn_accel_radps2
      << YAML::Key << "laser_offset_m" << YAML::Value << r.laser_offset_m << YAML::EndMap;
  const OdometryOptions& o = s.odometry;
  out << YAML::Key << "odometry" << YAML::Value << YAML::BeginMap
      << YAML::Key << "rate_hz" << YAML::Value << o.rate_hz
      << YAML::Key << "left_radius_error" << YAML::Value << o.left_radius_error
      << YAML::Key << "right_radius_error" << YAML::Value << o.right_radius_error
      << YAML::Key << "wheel_base_error" << YAML::Value << o.wheel_base_error
      << YAML::Key << "ticks_per_rev" << YAML::Value << o.ticks_per_rev
      << YAML::Key << "noise" << YAML::Value << o.noise << YAML::EndMap;
  const LaserOptions& l = s.laser;
  out << YAML::Key << "laser" << YAML::Value << YAML::BeginMap
      << YAML::Key << "beams" << YAML::Value << l.beams
      << YAML::Key << "fov_deg" << YAML::Value << l.fov_deg
      << YAML::Key << "max_range_m" << YAML::Value << l.max_range_m
      << YAML::Key << "rate_hz" << YAML::Value << l.rate_hz
      << YAML::Key << "range_sigma_m" << YAML::Value << l.range_sigma_m
      << YAML::Key << "spurious_rate" << YAML::Value << l.spurious_rate
      << YAML::Key << "dropout_rate" << YAML::Value << l.dropout_rate << YAML::EndMap;
  if (s.route) {
    out << YAML::Key << "route" << YAML::Value << YAML::BeginMap << YAML::Key << "waypoints"
        << YAML::Value;
    EmitPoints(out, s.route->waypoints);
    out << YAML::Key << "laps" << YAML::Value << s.route->laps
        << YAML::Key << "closed" << YAML::Value << s.route->closed
        << YAML::Key << "speed_mps" << YAML::Value << s.route->speed_mps
        << YAML::Key << "tolerance_m" << YAML::Value << s.route->tolerance_m << YAML::EndMap;
  }
  if (!s.commands.empty()) {
    out << YAML::Key << "commands" << YAML::Value << YAML::BeginSeq;
    for (const Command& c : s.commands) {
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "v" << YAML::Value << c.v_mps
          << YAML::Key << "w" << YAML::Value << c.w_radps << YAML::Key << "duration_s"
          << YAML::Value << c.duration_s << YAML::EndMap;
    }
    out << YAML::EndSeq;
  }
  out << YAML::Key << "events" << YAML::Value << YAML::BeginSeq;
  for (const EventSpec& e : s.events) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value
        << EventKindName(e.kind) << YAML::Key << "time_s" << YAML::Value << e.time_s;
    const char* wheel = e.wheel == Wheel::kLeft ? "left" : "right";
    switch (e.kind) {
      case EventKind::kWheelSlip:
        out << YAML::Key << "wheel" << YAML::Value << wheel << YAML::Key << "duration_s"
            << YAML::Value << e.duration_s;
        break;
      case EventKind::kBump:
        out << YAML::Key << "direction_deg" << YAML::Value << e.direction_deg << YAML::Key
            << "turn_deg" << YAML::Value << e.turn_deg;
        break;
      case EventKind::kEncoderSpike:
        out << YAML::Key << "wheel" << YAML::Value << wheel;
        break;
      case EventKind::kCorruptedScan: break;
    }
    out << YAML::Key << "magnitude" << YAML::Value << e.magnitude << YAML::EndMap;
  }
  out << YAML::EndSeq;
  const EventRates& er = s.event_rates;
  out << YAML::Key << "event_rates" << YAML::Value << YAML::BeginMap
      << YAML::Key << "wheel_slip_per_m" << YAML::Value << er.wheel_slip_per_m
      << YAML::Key << "bump_per_m" << YAML::Value << er.bump_per_m
      << YAML::Key << "encoder_spike_per_m" << YAML::Value << er.encoder_spike_per_m
      << YAML::Key << "corrupted_scan_per_m" << YAML::Value << er.corrupted_scan_per_m
      << YAML::EndMap;
  out << YAML::Key << "people" << YAML::Value << YAML::BeginSeq;
  for (const PersonSpec& p : s.people) {
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value;
    EmitPoints(out, p.path);
    out << YAML::Key << "speed_mps" << YAML::Value << p.speed_mps << YAML::Key << "radius_m"
        << YAML::Value << p.radius_m << YAML::Key << "loop" << YAML::Value << p.loop
        << YAML::Key << "start_time_s" << YAML::Value << p.start_time_s << YAML::EndMap;
  }
  out << YAML::EndSeq;
  if (!s.slam_config_yaml.empty()) {
    out << YAML::Key << "slam" << YAML::Value << YAML::Load(s.slam_config_yaml);
  }
  out << YAML::Key << "expect" << YAML::Value << YAML::BeginMap;
  for (const auto& [metric, bound] : s.expect) out << YAML::Key << metric << YAML::Value << bound;
  out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dpsim
