#include "dpsim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "dpsim/yaml_file.hpp"
#include "dpslam/error.hpp"
#include "dpslam/io/input_file.hpp"
#include "format.hpp"
#include "yaml_reader.hpp"

namespace dpsim {
namespace {

using internal::FormatNumber;
using internal::MapReader;
using internal::Range;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr std::size_t kMaxListItems = 100000;
constexpr std::size_t kMaxWaypoints = 10000;
constexpr std::size_t kMaxPeople = 1000;

// --- Reading (types only; ValidateScenario checks the values) ------------------------------

RobotOptions ReadRobot(const MapReader& r) {
  r.AllowOnly({"wheel_base_m", "wheel_radius_m", "radius_m", "max_speed_mps", "max_accel_mps2",
               "max_turn_rate_radps", "max_turn_accel_radps2", "laser_offset_m", "laser_offset_y_m",
               "laser_offset_param"});
  RobotOptions o;
  o.wheel_base_m = r.Double("wheel_base_m", o.wheel_base_m);
  o.wheel_radius_m = r.Double("wheel_radius_m", o.wheel_radius_m);
  o.radius_m = r.Double("radius_m", o.radius_m);
  o.max_speed_mps = r.Double("max_speed_mps", o.max_speed_mps);
  o.max_accel_mps2 = r.Double("max_accel_mps2", o.max_accel_mps2);
  o.max_turn_rate_radps = r.Double("max_turn_rate_radps", o.max_turn_rate_radps);
  o.max_turn_accel_radps2 = r.Double("max_turn_accel_radps2", o.max_turn_accel_radps2);
  o.laser_offset_m = r.Double("laser_offset_m", o.laser_offset_m);
  o.laser_offset_y_m = r.Double("laser_offset_y_m", o.laser_offset_y_m);
  o.laser_offset_param = r.Bool("laser_offset_param", o.laser_offset_param);
  return o;
}

OdometryOptions ReadOdometry(const MapReader& r) {
  r.AllowOnly({"rate_hz", "left_radius_error", "right_radius_error", "wheel_base_error",
               "ticks_per_rev", "noise"});
  OdometryOptions o;
  o.rate_hz = r.Double("rate_hz", o.rate_hz);
  o.left_radius_error = r.Double("left_radius_error", o.left_radius_error);
  o.right_radius_error = r.Double("right_radius_error", o.right_radius_error);
  o.wheel_base_error = r.Double("wheel_base_error", o.wheel_base_error);
  o.ticks_per_rev = r.Int("ticks_per_rev", o.ticks_per_rev);
  o.noise = r.Double("noise", o.noise);
  return o;
}

LaserOptions ReadLaser(const MapReader& r) {
  r.AllowOnly({"beams", "fov_deg", "max_range_m", "rate_hz", "range_sigma_m", "spurious_rate",
               "dropout_rate"});
  LaserOptions o;
  o.beams = r.Int("beams", o.beams);
  o.fov_deg = r.Double("fov_deg", o.fov_deg);
  o.max_range_m = r.Double("max_range_m", o.max_range_m);
  o.rate_hz = r.Double("rate_hz", o.rate_hz);
  o.range_sigma_m = r.Double("range_sigma_m", o.range_sigma_m);
  o.spurious_rate = r.Double("spurious_rate", o.spurious_rate);
  o.dropout_rate = r.Double("dropout_rate", o.dropout_rate);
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
  e.time_s = r.Double("time_s", 0.0);
  if (kind == "wheel_slip") {
    r.AllowOnly({"kind", "time_s", "wheel", "duration_s", "magnitude"});
    e.kind = EventKind::kWheelSlip;
    e.wheel = ReadWheel(r);
    e.duration_s = r.Double("duration_s", 0.5);
    e.magnitude = r.Double("magnitude", 0.5);
  } else if (kind == "bump") {
    r.AllowOnly({"kind", "time_s", "magnitude", "direction_deg", "turn_deg"});
    e.kind = EventKind::kBump;
    e.magnitude = r.Double("magnitude", 0.1);
    e.direction_deg = r.Double("direction_deg", 90.0);
    e.turn_deg = r.Double("turn_deg", 5.0);
  } else if (kind == "encoder_spike") {
    r.AllowOnly({"kind", "time_s", "wheel", "magnitude"});
    e.kind = EventKind::kEncoderSpike;
    e.wheel = ReadWheel(r);
    e.magnitude = r.Double("magnitude", 200.0);
  } else if (kind == "corrupted_scan") {
    r.AllowOnly({"kind", "time_s", "magnitude"});
    e.kind = EventKind::kCorruptedScan;
    e.magnitude = r.Double("magnitude", 0.5);
  } else {
    r.Fail("kind", "unknown event kind '" + kind +
                       "' (known: wheel_slip, bump, encoder_spike, corrupted_scan)");
  }
  return e;
}

Route ReadRoute(const MapReader& r) {
  r.AllowOnly({"waypoints", "laps", "closed", "speed_mps", "tolerance_m", "stuck_timeout_s"});
  Route route;
  route.waypoints = r.Points("waypoints", 2);
  route.laps = r.Int("laps", 1);
  route.closed = r.Bool("closed", true);
  route.speed_mps = r.Double("speed_mps", route.speed_mps);
  route.tolerance_m = r.Double("tolerance_m", route.tolerance_m);
  route.stuck_timeout_s = r.Double("stuck_timeout_s", route.stuck_timeout_s);
  return route;
}

PersonSpec ReadPerson(const MapReader& p) {
  p.AllowOnly({"path", "speed_mps", "radius_m", "loop", "start_time_s"});
  PersonSpec person;
  person.path = p.Points("path", 2);
  person.speed_mps = p.Double("speed_mps", person.speed_mps);
  person.radius_m = p.Double("radius_m", person.radius_m);
  person.loop = p.Bool("loop", false);
  person.start_time_s = p.Double("start_time_s", 0.0);
  return person;
}

// `world:` resolved against the scenario's folder; it must be a readable file.
std::filesystem::path ReadWorldPath(const MapReader& top, const std::filesystem::path& path) {
  const std::string world = top.String("world", "");
  if (world.empty()) top.Fail("world", "is required (a world file relative to the scenario)");
  std::filesystem::path resolved = std::filesystem::path(world).is_absolute()
                                       ? std::filesystem::path(world)
                                       : path.parent_path() / world;
  resolved = resolved.lexically_normal();
  try {
    dpslam::CheckInputFile(resolved);
  } catch (const dpslam::InputError& e) {
    top.Fail("world", "world file " + e.file() + ": " + e.message());
  }
  return resolved;
}

void ReadMotion(const MapReader& top, Scenario& s) {
  if (top.Has("start")) {
    const std::vector<double> start = top.Doubles("start");
    if (start.size() != 3) top.Fail("start", "must be [x, y, theta_deg]");
    if (std::abs(start[2]) > 3600.0) {
      top.Fail("start", FormatNumber(start[2]) + " deg is outside the allowed range [-3600, 3600]");
    }
    s.start = Pose2{start[0], start[1], dpslam::WrapAngle(start[2] * kDegToRad)};
  }
  if (top.Has("route") && top.Has("commands")) {
    top.Fail("commands", "give either route or commands, not both");
  }
  if (top.Has("route")) s.route = ReadRoute(top.Map("route"));
  for (const MapReader& c : top.MapList("commands")) {
    c.AllowOnly({"v", "w", "duration_s"});
    if (!c.Has("duration_s")) c.Fail("duration_s", "is required");
    s.commands.push_back({c.Double("v", 0.0), c.Double("w", 0.0), c.Double("duration_s", 1.0)});
  }
}

void ReadEvents(const MapReader& top, Scenario& s) {
  for (const MapReader& e : top.MapList("events")) s.events.push_back(ReadEvent(e));
  if (top.Has("event_rates")) {
    const MapReader r = top.Map("event_rates");
    r.AllowOnly({"wheel_slip_per_m", "bump_per_m", "encoder_spike_per_m", "corrupted_scan_per_m"});
    s.event_rates.wheel_slip_per_m = r.Double("wheel_slip_per_m", 0.0);
    s.event_rates.bump_per_m = r.Double("bump_per_m", 0.0);
    s.event_rates.encoder_spike_per_m = r.Double("encoder_spike_per_m", 0.0);
    s.event_rates.corrupted_scan_per_m = r.Double("corrupted_scan_per_m", 0.0);
  }
  for (const MapReader& p : top.MapList("people")) s.people.push_back(ReadPerson(p));
}

std::string NodeToYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return out.c_str();
}

// True when `key` names a metric of `known`, itself or with a `_min` / `_max` suffix.
bool IsKnownMetric(const std::string& key, const std::vector<std::string>& known) {
  auto has = [&](const std::string& name) {
    return std::find(known.begin(), known.end(), name) != known.end();
  };
  if (has(key)) return true;
  for (const char* suffix : {"_min", "_max"}) {
    const std::string s(suffix);
    if (key.size() > s.size() && key.compare(key.size() - s.size(), s.size(), s) == 0 &&
        has(key.substr(0, key.size() - s.size()))) {
      return true;
    }
  }
  return false;
}

void ReadSlamAndExpect(const MapReader& top, const ScenarioLoadOptions& options, Scenario& s) {
  if (top.Has("slam")) {
    const YAML::Node slam = top.Raw("slam");
    if (!slam.IsMap()) top.Fail("slam", "must be a map of SLAM settings");
    s.slam_config_yaml = NodeToYaml(slam) + "\n";
  }
  if (!top.Has("expect")) return;
  const MapReader e = top.Map("expect");
  for (const auto& entry : e.node()) {
    const std::string key = entry.first.as<std::string>();
    if (!options.known_metrics.empty() && !IsKnownMetric(key, options.known_metrics)) {
      std::string list;
      for (const std::string& name : options.known_metrics)
        list += (list.empty() ? "" : ", ") + name;
      e.Fail(key, "unknown metric (eval produces: " + list + "; a _min or _max suffix is allowed)");
    }
    s.expect[key] = e.Double(key, 0.0);
  }
}

// --- Emitting ---------------------------------------------------------------------------------

void EmitPoints(YAML::Emitter& out, const std::vector<Point2>& points) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Point2 p : points) out << YAML::Flow << YAML::BeginSeq << p.x << p.y << YAML::EndSeq;
  out << YAML::EndSeq;
}

// key: value pairs of one map, in order.
template <typename... Pairs>
void EmitMap(YAML::Emitter& out, const char* key, const Pairs&... pairs) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  ((out << YAML::Key << pairs.first << YAML::Value << pairs.second), ...);
  out << YAML::EndMap;
}

template <typename T>
std::pair<const char*, T> KV(const char* key, T value) {
  return {key, value};
}

void EmitRobotAndSensors(YAML::Emitter& out, const Scenario& s) {
  const RobotOptions& r = s.robot;
  EmitMap(out, "robot", KV("wheel_base_m", r.wheel_base_m), KV("wheel_radius_m", r.wheel_radius_m),
          KV("radius_m", r.radius_m), KV("max_speed_mps", r.max_speed_mps),
          KV("max_accel_mps2", r.max_accel_mps2), KV("max_turn_rate_radps", r.max_turn_rate_radps),
          KV("max_turn_accel_radps2", r.max_turn_accel_radps2),
          KV("laser_offset_m", r.laser_offset_m), KV("laser_offset_y_m", r.laser_offset_y_m),
          KV("laser_offset_param", r.laser_offset_param));
  const OdometryOptions& o = s.odometry;
  EmitMap(out, "odometry", KV("rate_hz", o.rate_hz), KV("left_radius_error", o.left_radius_error),
          KV("right_radius_error", o.right_radius_error),
          KV("wheel_base_error", o.wheel_base_error), KV("ticks_per_rev", o.ticks_per_rev),
          KV("noise", o.noise));
  const LaserOptions& l = s.laser;
  EmitMap(out, "laser", KV("beams", l.beams), KV("fov_deg", l.fov_deg),
          KV("max_range_m", l.max_range_m), KV("rate_hz", l.rate_hz),
          KV("range_sigma_m", l.range_sigma_m), KV("spurious_rate", l.spurious_rate),
          KV("dropout_rate", l.dropout_rate));
}

void EmitRouteAndCommands(YAML::Emitter& out, const Scenario& s) {
  if (s.route) {
    out << YAML::Key << "route" << YAML::Value << YAML::BeginMap << YAML::Key << "waypoints"
        << YAML::Value;
    EmitPoints(out, s.route->waypoints);
    out << YAML::Key << "laps" << YAML::Value << s.route->laps << YAML::Key << "closed"
        << YAML::Value << s.route->closed << YAML::Key << "speed_mps" << YAML::Value
        << s.route->speed_mps << YAML::Key << "tolerance_m" << YAML::Value << s.route->tolerance_m
        << YAML::Key << "stuck_timeout_s" << YAML::Value << s.route->stuck_timeout_s
        << YAML::EndMap;
  }
  if (s.commands.empty()) return;
  out << YAML::Key << "commands" << YAML::Value << YAML::BeginSeq;
  for (const Command& c : s.commands) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "v" << YAML::Value << c.v_mps << YAML::Key
        << "w" << YAML::Value << c.w_radps << YAML::Key << "duration_s" << YAML::Value
        << c.duration_s << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

void EmitEvents(YAML::Emitter& out, const Scenario& s) {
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
      case EventKind::kCorruptedScan:
        break;
    }
    out << YAML::Key << "magnitude" << YAML::Value << e.magnitude << YAML::EndMap;
  }
  out << YAML::EndSeq;
  const EventRates& er = s.event_rates;
  EmitMap(out, "event_rates", KV("wheel_slip_per_m", er.wheel_slip_per_m),
          KV("bump_per_m", er.bump_per_m), KV("encoder_spike_per_m", er.encoder_spike_per_m),
          KV("corrupted_scan_per_m", er.corrupted_scan_per_m));
}

void EmitPeople(YAML::Emitter& out, const Scenario& s) {
  out << YAML::Key << "people" << YAML::Value << YAML::BeginSeq;
  for (const PersonSpec& p : s.people) {
    out << YAML::BeginMap << YAML::Key << "path" << YAML::Value;
    EmitPoints(out, p.path);
    out << YAML::Key << "speed_mps" << YAML::Value << p.speed_mps << YAML::Key << "radius_m"
        << YAML::Value << p.radius_m << YAML::Key << "loop" << YAML::Value << p.loop << YAML::Key
        << "start_time_s" << YAML::Value << p.start_time_s << YAML::EndMap;
  }
  out << YAML::EndSeq;
}

// --- Validation -------------------------------------------------------------------------------

double SegmentDistance(Point2 p, Point2 a, Point2 b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double length_sq = dx * dx + dy * dy;
  const double t = length_sq > 0.0
                       ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length_sq, 0.0, 1.0)
                       : 0.0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// What the robot's disc at the start pose overlaps, or "" when it is free.
std::string StartObstruction(const Scenario& s) {
  const Pose2 start = StartPose(s);
  const Point2 p{start.x, start.y};
  const double r = s.robot.radius_m;
  if (s.world.image && s.world.image->Occupied(p)) return "overlaps a wall of the image";
  for (const Segment& seg : WallSegments(s.world)) {
    if (SegmentDistance(p, seg.a, seg.b) < r) return "overlaps a wall";
  }
  for (const CircleObstacle& c : s.world.circles) {
    if (std::hypot(p.x - c.center.x, p.y - c.center.y) < r + c.radius_m) return "overlaps a circle";
  }
  for (const BoxObstacle& box : s.world.boxes) {
    const Pose2 local =
        Pose2{box.center.x, box.center.y, box.angle_rad}.Inverse() * Pose2{p.x, p.y, 0.0};
    const double dx = std::max(std::abs(local.x) - box.width_m / 2.0, 0.0);
    const double dy = std::max(std::abs(local.y) - box.height_m / 2.0, 0.0);
    if (std::hypot(dx, dy) < r) return "overlaps a box";
  }
  return "";
}

double RouteLength(const Route& route) {
  double lap = 0.0;
  const auto& w = route.waypoints;
  for (std::size_t i = 0; i + 1 < w.size(); ++i)
    lap += std::hypot(w[i + 1].x - w[i].x, w[i + 1].y - w[i].y);
  if (!route.closed) return lap;
  if (w.size() >= 2) lap += std::hypot(w.front().x - w.back().x, w.front().y - w.back().y);
  return lap * route.laps;
}

// Checks values of a scenario against the limits (scenario.hpp); errors name the field.
class Limits {
 public:
  explicit Limits(const Scenario& s) : s_(s) {}

  [[noreturn]] void Fail(const std::string& field, const std::string& message) const {
    throw dpslam::InputError(s_.source.string(), 0, field, message);
  }
  void In(const std::string& field, double value, const Range& range) const {
    if (!std::isfinite(value) || !range.Contains(value)) {
      Fail(field, FormatNumber(value) + " is outside the allowed range " + range.Text());
    }
  }
  void Count(const std::string& field, std::size_t count, std::size_t max) const {
    if (count > max) {
      Fail(field,
           std::to_string(count) + " entries, more than the " + std::to_string(max) + " allowed");
    }
  }

 private:
  const Scenario& s_;
};

void CheckRobotAndSensors(const Scenario& s, const Limits& l) {
  const RobotOptions& r = s.robot;
  l.In("robot.wheel_base_m", r.wheel_base_m, Range::AboveZero(10, "m"));
  l.In("robot.wheel_radius_m", r.wheel_radius_m, Range::AboveZero(5, "m"));
  l.In("robot.radius_m", r.radius_m, Range::AboveZero(10, "m"));
  l.In("robot.max_speed_mps", r.max_speed_mps, Range::AboveZero(20, "m/s"));
  l.In("robot.max_accel_mps2", r.max_accel_mps2, Range::AboveZero(1e6, "m/s^2"));
  l.In("robot.max_turn_rate_radps", r.max_turn_rate_radps, Range::AboveZero(100, "rad/s"));
  l.In("robot.max_turn_accel_radps2", r.max_turn_accel_radps2, Range::AboveZero(1e6, "rad/s^2"));
  if (std::hypot(r.laser_offset_m, r.laser_offset_y_m) >= r.radius_m) {
    // A laser outside the body could poke into a wall, and a ray that starts inside a Box2D
    // shape does not see that shape.
    l.Fail(r.laser_offset_y_m != 0.0 ? "robot.laser_offset_y_m" : "robot.laser_offset_m",
           "must be less than robot.radius_m (the laser sits on the body; the distance of the "
           "laser from the pivot counts)");
  }
  l.In("robot.laser_offset_m", r.laser_offset_m, Range::Closed(0, r.radius_m, "m"));
  l.In("robot.laser_offset_y_m", r.laser_offset_y_m, Range::Closed(-r.radius_m, r.radius_m, "m"));
  const OdometryOptions& o = s.odometry;
  l.In("odometry.rate_hz", o.rate_hz, Range::AboveZero(200, "Hz"));
  const Range error{-0.5, 0.5, "", true, true};
  l.In("odometry.left_radius_error", o.left_radius_error, error);
  l.In("odometry.right_radius_error", o.right_radius_error, error);
  l.In("odometry.wheel_base_error", o.wheel_base_error, error);
  l.In("odometry.ticks_per_rev", o.ticks_per_rev, Range::Closed(1, 1e7, "ticks"));
  l.In("odometry.noise", o.noise, Range::Closed(0, 1, "m"));
  const LaserOptions& la = s.laser;
  l.In("laser.beams", la.beams, Range::Closed(2, 10000, "beams"));
  l.In("laser.fov_deg", la.fov_deg, Range::AboveZero(360, "deg"));
  l.In("laser.max_range_m", la.max_range_m, Range::AboveZero(1000, "m"));
  l.In("laser.rate_hz", la.rate_hz, Range::AboveZero(100, "Hz"));
  l.In("laser.range_sigma_m", la.range_sigma_m, Range::Closed(0, 10, "m"));
  l.In("laser.spurious_rate", la.spurious_rate, Range::Closed(0, 1, ""));
  l.In("laser.dropout_rate", la.dropout_rate, Range::Closed(0, 1, ""));
}

void CheckPath(const std::string& field, const std::vector<Point2>& points, const Limits& l) {
  for (const Point2 p : points) {
    if (std::abs(p.x) > kMaxWorldCoordinate_m || std::abs(p.y) > kMaxWorldCoordinate_m) {
      l.Fail(field, "coordinates must lie within +-" + FormatNumber(kMaxWorldCoordinate_m) + " m");
    }
  }
}

void CheckMotion(const Scenario& s, const Limits& l) {
  const bool has_route = s.route.has_value();
  if (has_route && !s.commands.empty())
    l.Fail("commands", "give either route or commands, not both");
  if (!has_route && s.commands.empty() && s.duration_s <= 0.0) {
    l.Fail("route", "needs a route, commands, or a duration_s to stand still");
  }
  if (has_route) {
    const Route& r = *s.route;
    if (r.waypoints.size() < 2) l.Fail("route.waypoints", "needs at least 2 points");
    l.Count("route.waypoints", r.waypoints.size(), kMaxWaypoints);
    CheckPath("route.waypoints", r.waypoints, l);
    l.In("route.laps", r.laps, Range::Closed(1, 10000, "laps"));
    l.In("route.speed_mps", r.speed_mps,
         Range::AboveZero(s.robot.max_speed_mps, "m/s (robot.max_speed_mps)"));
    l.In("route.tolerance_m", r.tolerance_m, Range::AboveZero(100, "m"));
    l.In("route.stuck_timeout_s", r.stuck_timeout_s, Range::Closed(0, kMaxSimTime_s, "s"));
  }
  l.Count("commands", s.commands.size(), kMaxListItems);
  for (std::size_t i = 0; i < s.commands.size(); ++i) {
    const std::string at = "commands[" + std::to_string(i) + "].";
    l.In(at + "v", s.commands[i].v_mps, Range::Closed(-20, 20, "m/s"));
    l.In(at + "w", s.commands[i].w_radps, Range::Closed(-100, 100, "rad/s"));
    l.In(at + "duration_s", s.commands[i].duration_s, Range::AboveZero(kMaxSimTime_s, "s"));
  }
}

void CheckEventsAndPeople(const Scenario& s, const Limits& l) {
  l.Count("events", s.events.size(), kMaxListItems);
  const Range angle = Range::Closed(-3600, 3600, "deg");
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    const EventSpec& e = s.events[i];
    const std::string at = "events[" + std::to_string(i) + "].";
    l.In(at + "time_s", e.time_s, Range::Closed(0, kMaxSimTime_s, "s"));
    switch (e.kind) {
      case EventKind::kWheelSlip:
        l.In(at + "duration_s", e.duration_s, Range::AboveZero(3600, "s"));
        l.In(at + "magnitude", e.magnitude, Range::Closed(0, 1, ""));
        break;
      case EventKind::kBump:
        l.In(at + "magnitude", e.magnitude, Range::Closed(0, 10, "m"));
        l.In(at + "direction_deg", e.direction_deg, angle);
        l.In(at + "turn_deg", e.turn_deg, angle);
        break;
      case EventKind::kEncoderSpike:
        l.In(at + "magnitude", e.magnitude, Range::Closed(-1e6, 1e6, "ticks"));
        if (e.magnitude != std::round(e.magnitude)) {
          l.Fail(at + "magnitude", "must be a whole number of ticks");
        }
        break;
      case EventKind::kCorruptedScan:
        l.In(at + "magnitude", e.magnitude, Range::Closed(0, 1, ""));
        break;
    }
  }
  const Range rate = Range::Closed(0, 100, "per m");
  l.In("event_rates.wheel_slip_per_m", s.event_rates.wheel_slip_per_m, rate);
  l.In("event_rates.bump_per_m", s.event_rates.bump_per_m, rate);
  l.In("event_rates.encoder_spike_per_m", s.event_rates.encoder_spike_per_m, rate);
  l.In("event_rates.corrupted_scan_per_m", s.event_rates.corrupted_scan_per_m, rate);
  l.Count("people", s.people.size(), kMaxPeople);
  for (std::size_t i = 0; i < s.people.size(); ++i) {
    const PersonSpec& p = s.people[i];
    const std::string at = "people[" + std::to_string(i) + "].";
    if (p.path.size() < 2) l.Fail(at + "path", "needs at least 2 points");
    l.Count(at + "path", p.path.size(), kMaxWaypoints);
    CheckPath(at + "path", p.path, l);
    l.In(at + "speed_mps", p.speed_mps, Range::AboveZero(20, "m/s"));
    l.In(at + "radius_m", p.radius_m, Range::AboveZero(10, "m"));
    l.In(at + "start_time_s", p.start_time_s, Range::Closed(0, kMaxSimTime_s, "s"));
  }
}

// Simulated time, physics steps, log size and the ground-truth raster, before anything runs.
void CheckRunSize(const Scenario& s, std::uint64_t max_memory_bytes, const Limits& l) {
  const std::string field = s.duration_s > 0.0 ? "duration_s" : s.route ? "route" : "commands";
  const double limit_s = TimeLimit(s);
  if (!(limit_s <= kMaxSimTime_s)) {
    l.Fail(field, "the run may take " + FormatNumber(limit_s) +
                      " s of simulated time (for a route: 3 x its expected duration + 60 s), "
                      "more than the " +
                      FormatNumber(kMaxSimTime_s) + " s allowed");
  }
  const double steps = limit_s / s.physics_step_s;
  if (steps > kMaxPhysicsSteps) {
    l.Fail("physics_step_s", FormatNumber(limit_s) + " s at " + FormatNumber(s.physics_step_s) +
                                 " s per step is " + FormatNumber(std::ceil(steps)) +
                                 " physics steps, more than the " + FormatNumber(kMaxPhysicsSteps) +
                                 " allowed");
  }
  const double readings = limit_s * s.laser.rate_hz * s.laser.beams;
  if (readings > kMaxLoggedReadings) {
    l.Fail("laser.rate_hz", "the log would hold up to " + FormatNumber(readings) +
                                " laser readings (time x rate_hz x beams), more than the " +
                                FormatNumber(kMaxLoggedReadings) + " allowed");
  }
  if (limit_s * s.odometry.rate_hz > kMaxOdometryReadings) {
    l.Fail("odometry.rate_hz", "the log would hold up to " +
                                   FormatNumber(limit_s * s.odometry.rate_hz) +
                                   " odometry readings, more than the " +
                                   FormatNumber(kMaxOdometryReadings) + " allowed");
  }
  const RasterGrid grid = WorldRasterGrid(s.world, s.map_resolution_m);
  const double need = grid.cols * grid.rows * kRasterBytesPerPixel;
  if (!(need <= static_cast<double>(max_memory_bytes))) {
    l.Fail("map_resolution_m", "the ground-truth raster (world.pgm) would be " +
                                   FormatNumber(grid.cols) + " x " + FormatNumber(grid.rows) +
                                   " pixels, about " + dpslam::FormatBytes(need) +
                                   " with the map metrics over it, above the memory budget of " +
                                   dpslam::FormatBytes(static_cast<double>(max_memory_bytes)) +
                                   " (--max-memory); raise map_resolution_m or the budget");
  }
}

}  // namespace

const char* EventKindName(EventKind kind) {
  switch (kind) {
    case EventKind::kWheelSlip:
      return "wheel_slip";
    case EventKind::kBump:
      return "bump";
    case EventKind::kEncoderSpike:
      return "encoder_spike";
    case EventKind::kCorruptedScan:
      return "corrupted_scan";
  }
  return "unknown";
}

void ValidateScenario(const Scenario& s, std::uint64_t max_memory_bytes) {
  const Limits l(s);
  l.In("physics_step_s", s.physics_step_s, Range::Closed(1e-4, 0.05, "s"));
  l.In("map_resolution_m", s.map_resolution_m, Range::Closed(0.005, 1.0, "m"));
  l.In("duration_s", s.duration_s, Range::Closed(0, kMaxSimTime_s, "s"));
  CheckRobotAndSensors(s, l);
  CheckMotion(s, l);
  CheckEventsAndPeople(s, l);
  for (const auto& [metric, bound] : s.expect) {
    if (!std::isfinite(bound)) l.Fail("expect." + metric, "must be a finite number");
  }
  CheckRunSize(s, max_memory_bytes, l);
  if (const std::string what = StartObstruction(s); !what.empty()) {
    const Pose2 start = StartPose(s);
    l.Fail(s.start || !s.route ? "start" : "route.waypoints",
           "the robot (radius " + std::to_string(s.robot.radius_m).substr(0, 4) + " m) at (" +
               std::to_string(start.x) + ", " + std::to_string(start.y) + ") " + what);
  }
}

namespace {

Scenario ReadScenario(const YAML::Node& root, const std::filesystem::path& path,
                      const ScenarioLoadOptions& options) {
  const std::string file = path.string();
  const MapReader top(file, root, "");
  top.AllowOnly({"name", "world", "seed", "duration_s", "physics_step_s", "map_resolution_m",
                 "start", "robot", "odometry", "laser", "route", "commands", "events",
                 "event_rates", "people", "slam", "expect"});
  Scenario s;
  s.source = path;
  s.name = top.String("name", path.stem().string());
  s.world_path = ReadWorldPath(top, path);
  if (top.Has("seed")) {
    try {
      s.seed = top.Raw("seed").as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      top.Fail("seed", "must be a non-negative integer");
    }
  }
  s.duration_s = top.Double("duration_s", 0.0);
  s.physics_step_s = top.Double("physics_step_s", s.physics_step_s);
  s.map_resolution_m = top.Double("map_resolution_m", s.map_resolution_m);
  if (top.Has("robot")) s.robot = ReadRobot(top.Map("robot"));
  if (top.Has("odometry")) s.odometry = ReadOdometry(top.Map("odometry"));
  if (top.Has("laser")) s.laser = ReadLaser(top.Map("laser"));
  ReadMotion(top, s);
  ReadEvents(top, s);
  ReadSlamAndExpect(top, options, s);
  s.world = LoadWorld(s.world_path, options.max_memory_bytes);
  // Checks of values, several keys and the world, reported at the line of the key.
  try {
    ValidateScenario(s, options.max_memory_bytes);
  } catch (const dpslam::InputError& error) {
    throw dpslam::InputError(file, top.FieldLine(error.field()), error.field(), error.message());
  }
  // A world file describes a place: the start must lie within it (scenes built in code may
  // place a lone far wall).
  const Pose2 start = StartPose(s);
  const Bounds b = WorldBounds(s.world);
  if (start.x < b.min_x || start.x > b.max_x || start.y < b.min_y || start.y > b.max_y) {
    const std::string key = s.start || !s.route ? "start" : "route.waypoints";
    top.Fail(key, "the start (" + FormatNumber(start.x) + ", " + FormatNumber(start.y) +
                      ") lies outside the world (x " + FormatNumber(b.min_x) + " to " +
                      FormatNumber(b.max_x) + " m, y " + FormatNumber(b.min_y) + " to " +
                      FormatNumber(b.max_y) + " m)");
  }
  return s;
}

}  // namespace

Scenario LoadScenario(const std::filesystem::path& path, const ScenarioLoadOptions& options) {
  return ReadScenario(LoadYamlFile(path), path, options);
}

Scenario ParseScenario(const std::string& yaml_text, const std::filesystem::path& path,
                       const ScenarioLoadOptions& options) {
  return ReadScenario(ParseYaml(yaml_text, path.string()), path, options);
}

namespace {

// The first point of the leg a -> b (as its parameter t in [0, 1]) inside an obstacle of the
// world, and the obstacle's kind; t < 0 when the leg is clear.
struct LegHit {
  double t = -1.0;
  const char* what = "";
  void Take(double candidate, const char* kind) {
    if (candidate >= 0.0 && candidate <= 1.0 && (t < 0.0 || candidate < t)) {
      t = candidate;
      what = kind;
    }
  }
};

LegHit FirstObstacleOnLeg(const World& world, const std::vector<Segment>& walls, Point2 a,
                          Point2 b) {
  LegHit hit;
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  for (const Segment& seg : walls) {
    const double ex = seg.b.x - seg.a.x;
    const double ey = seg.b.y - seg.a.y;
    const double denom = dx * ey - dy * ex;
    if (denom == 0.0) continue;  // parallel: a wall along the leg does not block it
    const double t = ((seg.a.x - a.x) * ey - (seg.a.y - a.y) * ex) / denom;
    const double u = ((seg.a.x - a.x) * dy - (seg.a.y - a.y) * dx) / denom;
    if (u >= 0.0 && u <= 1.0) hit.Take(t, "a wall");
  }
  for (const BoxObstacle& box : world.boxes) {
    // The leg in the box's frame, clipped to the box (Liang-Barsky).
    const Pose2 inverse = Pose2{box.center.x, box.center.y, box.angle_rad}.Inverse();
    const Pose2 la = inverse * Pose2{a.x, a.y, 0.0};
    const Pose2 lb = inverse * Pose2{b.x, b.y, 0.0};
    const double d[2] = {lb.x - la.x, lb.y - la.y};
    const double p0[2] = {la.x, la.y};
    const double half[2] = {box.width_m / 2.0, box.height_m / 2.0};
    double t_in = 0.0;
    double t_out = 1.0;
    bool misses = false;
    for (int axis = 0; axis < 2 && !misses; ++axis) {
      if (d[axis] == 0.0) {
        misses = std::abs(p0[axis]) > half[axis];
        continue;
      }
      double t0 = (-half[axis] - p0[axis]) / d[axis];
      double t1 = (half[axis] - p0[axis]) / d[axis];
      if (t0 > t1) std::swap(t0, t1);
      t_in = std::max(t_in, t0);
      t_out = std::min(t_out, t1);
      misses = t_in > t_out;
    }
    if (!misses) hit.Take(t_in, "a box");
  }
  for (const CircleObstacle& circle : world.circles) {
    // |a + t (b - a) - c| = r: the smaller root, or 0 when a lies inside.
    const double fx = a.x - circle.center.x;
    const double fy = a.y - circle.center.y;
    const double qa = dx * dx + dy * dy;
    const double qb = 2.0 * (fx * dx + fy * dy);
    const double qc = fx * fx + fy * fy - circle.radius_m * circle.radius_m;
    if (qc <= 0.0) {
      hit.Take(0.0, "a circle");
    } else if (qa > 0.0 && qb * qb - 4.0 * qa * qc >= 0.0) {
      hit.Take((-qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa), "a circle");
    }
  }
  if (world.image) {
    // Steps of half a pixel; up to the first hit found so far, the rest cannot come earlier.
    const double length = std::hypot(dx, dy);
    const double limit = hit.t >= 0.0 ? hit.t : 1.0;
    const double steps = std::ceil(length / (0.5 * world.image->resolution_m));
    for (double i = 0.0; i <= steps && i / std::max(steps, 1.0) <= limit; i += 1.0) {
      const double t = i / std::max(steps, 1.0);
      if (world.image->Occupied(Point2{a.x + t * dx, a.y + t * dy})) {
        hit.Take(t, "an occupied pixel of the image");
        break;
      }
    }
  }
  return hit;
}

// "(x, y)" to the centimetre.
std::string FormatPoint(Point2 p) {
  auto number = [](double v) { return internal::FormatNumber(std::round(v * 100.0) / 100.0); };
  return "(" + number(p.x) + ", " + number(p.y) + ")";
}

}  // namespace

std::vector<std::string> RouteObstructions(const Scenario& s) {
  std::vector<std::string> found;
  if (!s.route || s.route->waypoints.empty()) return found;
  const auto& w = s.route->waypoints;
  const Pose2 start_pose = StartPose(s);
  const Point2 start{start_pose.x, start_pose.y};
  // (from, to, label) of every leg, waypoints numbered from 1 as in the file.
  struct Leg {
    Point2 from, to;
    std::string label;
  };
  std::vector<Leg> legs;
  if (std::hypot(w[0].x - start.x, w[0].y - start.y) > s.route->tolerance_m) {
    legs.push_back({start, w[0], "from the start to waypoint 1"});
  }
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    legs.push_back({w[i], w[i + 1], std::to_string(i + 1) + " -> " + std::to_string(i + 2)});
  }
  if (s.route->closed && w.size() >= 2) {
    legs.push_back({w.back(), w[0], std::to_string(w.size()) + " -> 1 (the lap's closing leg)"});
  }
  // Every leg against every obstacle: bounded, so that a hostile file (10,000 waypoints in an
  // image world of many outlines) cannot make the check take long.
  const std::vector<Segment> walls = WallSegments(s.world);
  double work = static_cast<double>(legs.size()) *
                static_cast<double>(walls.size() + s.world.boxes.size() + s.world.circles.size());
  if (s.world.image) {
    for (const Leg& leg : legs) {
      work += std::hypot(leg.to.x - leg.from.x, leg.to.y - leg.from.y) /
              (0.5 * s.world.image->resolution_m);
    }
  }
  constexpr double kMaxWork = 5e7;
  if (work > kMaxWork) {
    found.push_back("the route's " + std::to_string(legs.size()) +
                    " legs were not checked against the world (too many legs and obstacles)");
    return found;
  }
  for (const Leg& leg : legs) {
    const LegHit hit = FirstObstacleOnLeg(s.world, walls, leg.from, leg.to);
    if (hit.t < 0.0) continue;
    const Point2 at{leg.from.x + hit.t * (leg.to.x - leg.from.x),
                    leg.from.y + hit.t * (leg.to.y - leg.from.y)};
    found.push_back("route leg " + leg.label + ", from " + FormatPoint(leg.from) + " to " +
                    FormatPoint(leg.to) + ", enters " + hit.what + " at " + FormatPoint(at));
  }
  return found;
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
    const double turns =
        static_cast<double>(s.route->waypoints.size()) * static_cast<double>(s.route->laps);
    return RouteLength(*s.route) / s.route->speed_mps + 2.0 * turns;
  }
  return 0.0;
}

double TimeLimit(const Scenario& s) {
  if (s.route && s.duration_s <= 0.0) return 3.0 * ExpectedDuration(s) + 60.0;
  return ExpectedDuration(s);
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
  EmitRobotAndSensors(out, s);
  EmitRouteAndCommands(out, s);
  EmitEvents(out, s);
  EmitPeople(out, s);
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
